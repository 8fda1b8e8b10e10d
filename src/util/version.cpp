#include "glint/version.hpp"

namespace glint {

const char* version() noexcept { return GLINT_VERSION_STRING; }

}  // namespace glint
