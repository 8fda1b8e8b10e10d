// Textures as OpenGL's fixed-function texturing applies them: an RGB image
// decoded from PNG or JPEG, its mipmaps as glGenerateMipmap makes them, and
// sampling with GL_REPEAT and GL_LINEAR_MIPMAP_LINEAR.
#pragma once

#include "glint/image.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace glint {

// The largest texture side, GL_MAX_TEXTURE_SIZE of llvmpipe.
inline constexpr int max_texture_size = 16384;

// An RGB texture as glTexImage2D(GL_RGB8) holds it: rows from t = 0 (the
// image's bottom row, as OpenGL's texture origin is) upwards, then each
// mipmap level down to 1 x 1.
struct Texture {
  struct Level {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3 bytes, row t = 0 first
  };
  std::vector<Level> levels;  // level 0 (the image) first
  std::string name;           // the file it came from
};

// Decodes a PNG or JPEG (told apart by their signatures) to 8-bit RGB, first
// row at the top: 16-bit channels keep their high byte, gray becomes RGB, and
// alpha is dropped (textures are GL_RGB8). Throws InputError naming `name`
// for anything else, a damaged or truncated file, a side over
// max_texture_size, or more than max_pixels pixels.
Image decode_image(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_pixels = SIZE_MAX);

// decode_image of a file's bytes.
Image read_image(const std::filesystem::path& path, std::size_t max_pixels = SIZE_MAX);

// The texture of an image (first row at the top), with its mipmaps: level
// l + 1 is level l halved (at least 1 texel a side) and each texel the
// bilinear filter of level l at its center (GL_CLAMP_TO_EDGE), in 8-bit
// steps as llvmpipe's glGenerateMipmap computes it: 8-bit weights, each of
// the 3 interpolations rounded (for even sizes, the mean of 2 x 2 texels).
Texture make_texture(const Image& image, std::string name);

// Whether the levels are what make_texture lays out: level 0 of 1 to
// max_texture_size texels a side, each next one halved (at least 1) down to
// 1 x 1, each with its width * height * 3 bytes. Sampling needs no more.
bool valid_texture(const Texture& texture) noexcept;

// read_image then make_texture.
std::shared_ptr<const Texture> load_texture(const std::filesystem::path& path, std::size_t max_pixels = SIZE_MAX);

// The level of detail of a 2 x 2 pixel quad from the texture coordinates'
// differences across it (along x: the quad's right pixel less its left;
// along y: its lower pixel less its upper), as llvmpipe computes it:
// rho^2 = max((w ds/dx)^2 + (h dt/dx)^2, (w ds/dy)^2 + (h dt/dy)^2) over level
// 0's size, and lod = log2(rho^2) / 2 with log2 by its piecewise linear
// approximation (exact at powers of two).
float texture_lod(const Texture& texture, float ds_dx, float dt_dx, float ds_dy, float dt_dy) noexcept;

// The texel at (s, t) with GL_REPEAT, filtered with GL_LINEAR (lod <= 0) or
// GL_LINEAR_MIPMAP_LINEAR: bilinear within each of the two levels around
// lod, then between them, in 8-bit fixed point with 8-bit weights as llvmpipe
// filters 8-bit textures.
void sample_texture(const Texture& texture, float s, float t, float lod, std::uint8_t rgb[3]) noexcept;

}  // namespace glint
