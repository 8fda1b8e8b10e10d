// libFuzzer target: what the isolated model reader sends home (see fuzz_bodies.hpp).
#include "fuzz_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glint::fuzz::reply_one(data, size);
  return 0;
}
