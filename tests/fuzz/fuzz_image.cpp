// libFuzzer target: PNG and JPEG images, as textures (see fuzz_bodies.hpp).
#include "fuzz_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glint::fuzz::image_one(data, size);
  return 0;
}
