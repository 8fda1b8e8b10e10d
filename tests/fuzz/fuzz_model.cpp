// libFuzzer target: model files through assimp (see fuzz_bodies.hpp).
#include "fuzz_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glint::fuzz::model_one(data, size);
  return 0;
}
