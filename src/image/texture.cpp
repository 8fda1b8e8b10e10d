// Texture images (PNG through libpng, JPEG through libjpeg-turbo's TurboJPEG),
// mipmaps, and sampling as llvmpipe samples 8-bit textures.
#include "glint/texture.hpp"

#include "glint/error.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <csetjmp>
#include <cstring>
#include <fstream>
#include <iterator>

#if GLINT_PNG
#include <png.h>
#endif
#if GLINT_JPEG
#include <turbojpeg.h>
#endif

namespace glint {
namespace {

void check_size(const std::string& name, std::size_t width, std::size_t height, std::size_t max_pixels) {
  if (width == 0 || height == 0) throw InputError(name, "image has no pixels");
  if (width > max_texture_size || height > max_texture_size)
    throw InputError(name, "image of " + std::to_string(width) + " x " + std::to_string(height) +
                               " is larger than a texture may be (" + std::to_string(max_texture_size) + " a side)");
  if (width * height > max_pixels)
    throw InputError(name, "image of " + std::to_string(width) + " x " + std::to_string(height) +
                               " pixels is over the memory limit");
}

#if GLINT_PNG
// libpng reports errors by longjmp to the reader's setjmp; nothing with a
// destructor lives between the two but what PngRead holds, which outlives both.
struct PngRead {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
  std::size_t max_pixels = SIZE_MAX;
  char error[200] = "";
  Image image;
  std::vector<png_bytep> rows;
};

void png_on_error(png_structp png, png_const_charp message) {
  auto* r = static_cast<PngRead*>(png_get_error_ptr(png));
  std::snprintf(r->error, sizeof r->error, "%s", message);
  png_longjmp(png, 1);
}
void png_on_warning(png_structp, png_const_charp) {}

void png_read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<PngRead*>(png_get_io_ptr(png));
  if (n > r->bytes.size() - r->at) png_error(png, "truncated");
  std::memcpy(out, r->bytes.data() + r->at, n);
  r->at += n;
}

// False with r.error set where libpng stopped.
bool png_decode(PngRead& r) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, png_on_error, png_on_warning);
  if (!png) return std::snprintf(r.error, sizeof r.error, "out of memory"), false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    if (!r.error[0]) std::snprintf(r.error, sizeof r.error, "out of memory");
    return false;
  }
  png_set_read_fn(png, &r, png_read_bytes);
  png_set_user_limits(png, max_texture_size, max_texture_size);
  png_set_chunk_malloc_max(png, std::size_t{8} << 20);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  if (std::size_t{w} * h > r.max_pixels) png_error(png, "over the memory limit");
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 3 || png_get_bit_depth(png, info) != 8) png_error(png, "unexpected pixel format");
  r.image.width = static_cast<int>(w), r.image.height = static_cast<int>(h);
  r.image.rgb.resize(std::size_t{w} * h * 3);
  r.rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) r.rows[y] = r.image.pixel(0, static_cast<int>(y));
  png_read_image(png, r.rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}
#endif

Image decode_png(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_pixels) {
#if GLINT_PNG
  PngRead r;
  r.bytes = bytes;
  r.max_pixels = max_pixels;
  if (!png_decode(r)) throw InputError(name, std::string("damaged PNG: ") + r.error);
  return std::move(r.image);
#else
  (void)bytes, (void)max_pixels;
  throw InputError(name, "this build of glint reads no PNG (built without libpng)");
#endif
}

Image decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_pixels) {
#if GLINT_JPEG
  struct Handle {
    tjhandle h = tjInitDecompress();
    ~Handle() {
      if (h) tjDestroy(h);
    }
  } handle;
  if (!handle.h) throw InputError(name, "cannot start the JPEG decoder");
  if (bytes.size() > ULONG_MAX) throw InputError(name, "JPEG too large");
  const auto* data = bytes.data();
  const auto size = static_cast<unsigned long>(bytes.size());
  int w = 0, h = 0, subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(handle.h, data, size, &w, &h, &subsampling, &colorspace) != 0)
    throw InputError(name, std::string("damaged JPEG: ") + tjGetErrorStr2(handle.h));
  if (w <= 0 || h <= 0) throw InputError(name, "damaged JPEG: no image size in its header");
  check_size(name, static_cast<std::size_t>(std::max(w, 0)), static_cast<std::size_t>(std::max(h, 0)), max_pixels);
  Image image;
  image.width = w, image.height = h;
  image.rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  // Warnings (data missing or damaged) are errors too: a partly gray image is no texture.
  if (tjDecompress2(handle.h, data, size, image.rgb.data(), w, 0, h, TJPF_RGB, TJFLAG_STOPONWARNING) != 0)
    throw InputError(name, std::string("damaged JPEG: ") + tjGetErrorStr2(handle.h));
  return image;
#else
  (void)bytes, (void)max_pixels;
  throw InputError(name, "this build of glint reads no JPEG (built without libjpeg-turbo)");
#endif
}

// What llvmpipe's 8-bit lerp computes: a + w (b - a) / 256 rounded (halves
// up), w in [0, 255].
inline int lerp8(int w, int a, int b) noexcept { return a + ((w * (b - a) + 128) >> 8); }

// cvttss2si: toward zero, and INT_MIN where out of range or NaN.
inline std::int32_t to_int_truncated(float x) noexcept {
  return x > -2147483648.0f && x < 2147483648.0f ? static_cast<std::int32_t>(x) : INT32_MIN;
}

// A texel coordinate's two neighbors and the weight between them: the
// coordinate times the size in 1/256 texel, less half a texel.
struct Axis {
  int i0, i1, weight;
};
inline Axis repeat_axis(float coord, int size) noexcept {
  const std::int32_t fixed = to_int_truncated(coord * float(size) * 256.0f);
  const std::int64_t u = std::int64_t{fixed} - 128;
  const std::int64_t i = u >> 8;  // floor
  const int weight = static_cast<int>(u & 255);
  if ((size & (size - 1)) == 0)
    return {static_cast<int>(i & (size - 1)), static_cast<int>((i + 1) & (size - 1)), weight};
  const std::int64_t i0 = ((i % size) + size) % size;
  return {static_cast<int>(i0), static_cast<int>((i0 + 1) % size), weight};
}

// Bilinear between 4 texels, in llvmpipe's order: along s in both rows, then along t.
inline void bilinear(const Texture::Level& level, const Axis& s, const Axis& t, int out[3]) noexcept {
  const std::size_t row = static_cast<std::size_t>(level.width) * 3;
  const std::uint8_t* r0 = level.rgb.data() + static_cast<std::size_t>(t.i0) * row;
  const std::uint8_t* r1 = level.rgb.data() + static_cast<std::size_t>(t.i1) * row;
  const std::size_t a = static_cast<std::size_t>(s.i0) * 3, b = static_cast<std::size_t>(s.i1) * 3;
  for (int c = 0; c < 3; ++c) {
    const int lo = lerp8(s.weight, r0[a + c], r0[b + c]), hi = lerp8(s.weight, r1[a + c], r1[b + c]);
    out[c] = lerp8(t.weight, lo, hi);
  }
}

void sample_level(const Texture::Level& level, float s, float t, int out[3]) noexcept {
  bilinear(level, repeat_axis(s, level.width), repeat_axis(t, level.height), out);
}

}  // namespace

Image decode_image(std::span<const std::uint8_t> bytes, const std::string& name, std::size_t max_pixels) {
  static constexpr std::uint8_t png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= 8 && std::equal(std::begin(png_signature), std::end(png_signature), bytes.begin())) {
    Image image = decode_png(bytes, name, max_pixels);
    check_size(name, static_cast<std::size_t>(image.width), static_cast<std::size_t>(image.height), max_pixels);
    return image;
  }
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
    return decode_jpeg(bytes, name, max_pixels);
  throw InputError(name, bytes.empty() ? "empty file, not an image" : "not a PNG or JPEG image");
}

Image read_image(const std::filesystem::path& path, std::size_t max_pixels) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name, "cannot open image");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  // An image of max_pixels takes at most 3 bytes a pixel uncompressed, with headers aside.
  const std::size_t cap = max_pixels > (SIZE_MAX - (std::size_t{1} << 20)) / 4 ? SIZE_MAX : 4 * max_pixels + (1u << 20);
  if (!ec && size > cap) throw InputError(name, "image file is over the memory limit");
  std::vector<std::uint8_t> bytes;
  if (!ec) bytes.reserve(static_cast<std::size_t>(size));
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(name, "cannot read image");
  return decode_image(bytes, name, max_pixels);
}

Texture make_texture(const Image& image, std::string name) {
  Texture texture;
  texture.name = std::move(name);
  Texture::Level base;
  base.width = image.width, base.height = image.height;
  base.rgb.resize(image.rgb.size());
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)  // the image's bottom row is t = 0
    std::memcpy(&base.rgb[static_cast<std::size_t>(y) * row], image.pixel(0, image.height - 1 - y), row);
  texture.levels.push_back(std::move(base));
  // Each level from the one above, sampled at its texel centers with
  // GL_CLAMP_TO_EDGE, as a linear blit of the whole level does.
  while (texture.levels.back().width > 1 || texture.levels.back().height > 1) {
    const Texture::Level& from = texture.levels.back();
    Texture::Level to;
    to.width = std::max(1, from.width / 2), to.height = std::max(1, from.height / 2);
    to.rgb.resize(static_cast<std::size_t>(to.width) * to.height * 3);
    const auto axis = [](int x, int to_size, int from_size) {
      // The texel center in the level above, exact for even sizes.
      const float u = (float(x) + 0.5f) * float(from_size) / float(to_size) - 0.5f;
      const float i = std::floor(u);
      const auto clamp = [&](float k) { return static_cast<int>(std::clamp(k, 0.0f, float(from_size - 1))); };
      return Axis{clamp(i), clamp(i + 1.0f), static_cast<int>((u - i) * 256.0f)};
    };
    for (int y = 0; y < to.height; ++y) {
      const Axis t = axis(y, to.height, from.height);
      for (int x = 0; x < to.width; ++x) {
        int c[3];
        bilinear(from, axis(x, to.width, from.width), t, c);
        std::uint8_t* out = &to.rgb[(static_cast<std::size_t>(y) * to.width + x) * 3];
        for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(c[k]);
      }
    }
    texture.levels.push_back(std::move(to));
  }
  return texture;
}

bool valid_texture(const Texture& texture) noexcept {
  if (texture.levels.empty()) return false;
  int w = texture.levels.front().width, h = texture.levels.front().height;
  if (w < 1 || h < 1 || w > max_texture_size || h > max_texture_size) return false;
  for (std::size_t l = 0; l < texture.levels.size(); ++l) {
    const Texture::Level& level = texture.levels[l];
    if (l > 0) w = std::max(1, w / 2), h = std::max(1, h / 2);
    if (level.width != w || level.height != h || level.rgb.size() != std::size_t(w) * std::size_t(h) * 3) return false;
  }
  return w == 1 && h == 1;
}

std::shared_ptr<const Texture> load_texture(const std::filesystem::path& path, std::size_t max_pixels) {
  // The mipmaps add a third to the image.
  return std::make_shared<const Texture>(make_texture(read_image(path, max_pixels), path.string()));
}

float texture_lod(const Texture& texture, float ds_dx, float dt_dx, float ds_dy, float dt_dy) noexcept {
  const float w = float(texture.levels.front().width), h = float(texture.levels.front().height);
  const float sx = ds_dx * w, tx = dt_dx * h, sy = ds_dy * w, ty = dt_dy * h;
  const float rho2 = std::max(sx * sx + tx * tx, sy * sy + ty * ty);
  // log2(x) ~ floor(log2(x)) - 1 + x / 2^floor(log2(x)), exact at powers of two.
  std::uint32_t bits;  // (std::bit_cast is not in every standard library glint is built with)
  std::memcpy(&bits, &rho2, sizeof bits);
  const int exponent = static_cast<int>((bits >> 23) & 0xFFu) - 127;
  const std::uint32_t mantissa_bits = (bits & 0x7FFFFFu) | 0x3F800000u;
  float mantissa;
  std::memcpy(&mantissa, &mantissa_bits, sizeof mantissa);
  return 0.5f * (float(exponent - 1) + mantissa);
}

void sample_texture(const Texture& texture, float s, float t, float lod, std::uint8_t rgb[3]) noexcept {
  int c[3];
  const int last = static_cast<int>(texture.levels.size()) - 1;
  if (!(lod > 0.0f) || last == 0) {  // magnified (or NaN): GL_LINEAR on level 0
    sample_level(texture.levels.front(), s, t, c);
  } else if (lod >= float(last)) {
    sample_level(texture.levels[static_cast<std::size_t>(last)], s, t, c);
  } else {
    const int level = static_cast<int>(lod);  // floor, lod > 0
    const int weight = static_cast<int>((lod - float(level)) * 256.0f);
    sample_level(texture.levels[static_cast<std::size_t>(level)], s, t, c);
    if (weight > 0) {
      int d[3];
      sample_level(texture.levels[static_cast<std::size_t>(level) + 1], s, t, d);
      for (int k = 0; k < 3; ++k) c[k] = lerp8(weight, c[k], d[k]);
    }
  }
  for (int k = 0; k < 3; ++k) rgb[k] = static_cast<std::uint8_t>(c[k]);
}

}  // namespace glint
