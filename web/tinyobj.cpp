// tinyobjloader's implementation, from Debian's header (the native build
// links Debian's compiled library instead).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
