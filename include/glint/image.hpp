// Images and their encoding (PNG, PPM).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// An 8-bit RGB image, first row at the top, with an alpha channel where the
// render has one.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;    // width * height * 3 bytes
  std::vector<std::uint8_t> alpha;  // width * height bytes, or empty: opaque

  std::uint8_t* pixel(int x, int y) noexcept { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* pixel(int x, int y) const noexcept { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

// Linear RGB floats, first row at the top: a render before clamping.
struct FloatImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // width * height * 3 floats

  float* pixel(int x, int y) noexcept { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const float* pixel(int x, int y) const noexcept { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

// How two images of one size differ, and a picture of it.
struct Difference {
  std::string label;       // "|phong - blinn-phong|"
  int max = 0;             // largest channel difference, 0..255
  std::size_t pixels = 0;  // pixels that differ in any channel
  int amplify = 1;         // the difference image is |a - b| times this
  Image image;
};

// The absolute difference of two images of one size, times `amplify`,
// clamped; `amplify` 0 chooses the largest power of two (up to 64) that keeps
// the largest difference at most 255. Throws InputError for another size.
Difference difference(const Image& a, const Image& b, int amplify = 0);

// Bytes as OpenGL writes a color to an 8-bit framebuffer: round(clamp(c, 0, 1) * 255).
Image to_bytes(const FloatImage& image);

// A linear color's byte as OpenGL writes it to an 8-bit sRGB framebuffer with
// GL_FRAMEBUFFER_SRGB: round(srgb(clamp(c, 0, 1)) * 255), srgb the transfer
// function of IEC 61966-2-1 (12.92 c up to 0.0031308, else 1.055 c^(1/2.4) - 0.055).
std::uint8_t srgb_byte(float linear) noexcept;

// Writes PNG or PPM, chosen by the extension (.png, .ppm); PNG with an alpha
// channel where the image has one (PPM has none). The image is written
// to a temporary file beside `path` and renamed into place, so a failure never
// leaves a partial image. Throws InputError when the path cannot be written.
// PNG is compressed on `threads` threads (0: one per core); its bytes are the
// same on any number.
void write_image(const Image& image, const std::filesystem::path& path, int threads = 0);

// The same to an open stream (standard output): `format` "png" or "ppm".
// Throws InputError naming `name` when it cannot be written.
void write_image(const Image& image, std::FILE* stream, std::string_view format, const std::string& name,
                 int threads = 0);

// True when `path` ends in an extension write_image knows.
bool is_image_path(const std::filesystem::path& path);

// Writes a float image as PFM (Portable Float Map, little-endian, rows from
// the bottom as the format has them), atomically as write_image.
void write_pfm(const FloatImage& image, const std::filesystem::path& path);

// Reads a PFM written by write_pfm (RGB, either byte order).
FloatImage read_pfm(const std::filesystem::path& path);

// Writes bytes to a file atomically as write_image does (for SVG and the like).
void write_file(const std::filesystem::path& path, std::string_view bytes);

// Reads a PNG written by write_image (or any 8-bit RGB/RGBA PNG).
Image read_png(const std::filesystem::path& path);

}  // namespace glint
