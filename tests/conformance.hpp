// Comparing glint's pixels with Mesa's.
#pragma once

#include "glint/image.hpp"

#include <filesystem>
#include <string>

namespace glint::testing {

// How two images of the same size differ.
struct ImageDiff {
  std::size_t pixels = 0;  // pixels compared
  std::size_t over = 0;    // pixels differing by more than the tolerance in any channel
  int max_difference = 0;  // largest channel difference, levels of 255
  double ppm() const { return pixels ? 1e6 * double(over) / double(pixels) : 0.0; }
};

// Compares channel by channel; `tolerance` is in levels of 255.
ImageDiff compare(const Image& a, const Image& b, int tolerance);

// The difference image: grey where they agree, |a - b| x 16 where they differ
// within tolerance, pure red where beyond it.
Image diff_image(const Image& a, const Image& b, int tolerance);

}  // namespace glint::testing
