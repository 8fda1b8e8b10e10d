#include "conformance.hpp"

#include <algorithm>
#include <cstdlib>

namespace glint::testing {

ImageDiff compare(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  d.pixels = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t p = 0; p < d.pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(a.rgb[3 * p + c]) - int(b.rgb[3 * p + c])));
    d.max_difference = std::max(d.max_difference, worst);
    if (worst > tolerance) ++d.over;
  }
  return d;
}

Image diff_image(const Image& a, const Image& b, int tolerance) {
  Image out = a;
  for (std::size_t p = 0; p < a.rgb.size() / 3; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(a.rgb[3 * p + c]) - int(b.rgb[3 * p + c])));
    const auto grey = static_cast<std::uint8_t>(std::min(64 + worst * 16, 255));
    if (worst > tolerance)
      out.rgb[3 * p] = 255, out.rgb[3 * p + 1] = 0, out.rgb[3 * p + 2] = 0;
    else
      out.rgb[3 * p] = out.rgb[3 * p + 1] = out.rgb[3 * p + 2] = grey;
  }
  return out;
}

}  // namespace glint::testing
