// Scratch folders for tests: each one new and of its own, so that test cases
// run as separate processes side by side (ctest -j) never share one.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace glint::testing {

// A new, empty folder under the system's temporary folder, named `prefix`
// and a random suffix.
inline std::filesystem::path scratch_dir(const std::string& prefix) {
  std::random_device random;
  for (;;) {
    const auto dir = std::filesystem::temp_directory_path() /
                     (prefix + "-" + std::to_string(random()) + "-" + std::to_string(random()));
    if (std::filesystem::create_directories(dir)) return dir;
  }
}

}  // namespace glint::testing
