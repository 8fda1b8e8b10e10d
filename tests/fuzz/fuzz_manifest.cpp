// libFuzzer target: glint batch's manifests (see fuzz_bodies.hpp).
#include "fuzz_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glint::fuzz::manifest_one(data, size);
  return 0;
}
