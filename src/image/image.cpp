#include "glint/image.hpp"

#include "glint/error.hpp"

#include "platform/platform.hpp"
#include "util/threads.hpp"

#if GLINT_PNG
#include <png.h>
#include <zlib.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

namespace glint {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

#if GLINT_PNG
// The PNG's image data: every row "sub"-filtered, as one zlib stream.
// Fast settings: renders are smooth with flat backgrounds, so the sub filter
// with run-length deflate at level 1 keeps files small at about a fifth of
// the default's encoding time (measured on a 1080p render). Bands of rows are
// deflated in parallel, each ending on a byte boundary (a sync flush) so that
// they join into one stream, their Adler-32 checksums combined; the bands do
// not depend on the thread count, nor do the file's bytes.
std::vector<unsigned char> png_image_data(const Image& image, int threads) {
  constexpr int band_rows = 32;
  const std::size_t channels = image.alpha.empty() ? 3 : 4;
  const std::size_t row = static_cast<std::size_t>(image.width) * channels;
  const int bands = std::max(1, (image.height + band_rows - 1) / band_rows);
  struct Band {
    std::unique_ptr<unsigned char[]> deflated;  // room for the worst case, written only as far as needed
    std::size_t size = 0;
    uLong adler = 1, bytes = 0;
    bool ok = false;
  };
  std::vector<Band> out(static_cast<std::size_t>(bands));
  const auto deflate_band = [&](int b) {
    Band& band = out[static_cast<std::size_t>(b)];
    const int y0 = b * band_rows, y1 = std::min(image.height, y0 + band_rows);
    thread_local std::vector<unsigned char> filtered;
    filtered.resize(static_cast<std::size_t>(std::max(0, y1 - y0)) * (row + 1));
    unsigned char* o = filtered.data();
    thread_local std::vector<std::uint8_t> rgba;
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* in = image.pixel(0, y);
      if (channels == 4) {  // RGB and alpha interleaved
        rgba.resize(row);
        const std::uint8_t* a = &image.alpha[static_cast<std::size_t>(y) * image.width];
        for (int x = 0; x < image.width; ++x)
          std::memcpy(&rgba[4 * std::size_t(x)], in + 3 * std::size_t(x), 3), rgba[4 * std::size_t(x) + 3] = a[x];
        in = rgba.data();
      }
      *o++ = 1;  // sub: each byte less the same channel of the pixel to its left
      std::memcpy(o, in, std::min(channels, row));
      for (std::size_t i = channels; i < row; ++i) o[i] = static_cast<unsigned char>(in[i] - in[i - channels]);
      o += row;
    }
    z_stream z{};
    if (deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) return;  // raw deflate: one header for all
    const uLong room = deflateBound(&z, static_cast<uLong>(filtered.size())) + 16;
    band.deflated.reset(new unsigned char[room]);
    z.next_in = filtered.data();
    z.avail_in = static_cast<uInt>(filtered.size());
    z.next_out = band.deflated.get();
    z.avail_out = static_cast<uInt>(room);
    const int status = deflate(&z, b + 1 == bands ? Z_FINISH : Z_SYNC_FLUSH);
    band.ok = (b + 1 == bands ? status == Z_STREAM_END : status == Z_OK) && z.avail_in == 0;
    band.size = z.total_out;
    deflateEnd(&z);
    band.bytes = static_cast<uLong>(filtered.size());
    band.adler = adler32(1, filtered.data(), static_cast<uInt>(filtered.size()));
  };
  const auto all = [&] {
    parallel_ranges(0, static_cast<std::size_t>(bands), 1, [&](std::size_t begin, std::size_t end) {
      for (auto b = static_cast<int>(begin); b != static_cast<int>(end); ++b) deflate_band(b);
    });
  };
  if (threads == 1) {
    for (int b = 0; b < bands; ++b) deflate_band(b);
  } else if (threads > 1) {
    Arena arena(threads);
    arena.execute(all);
  } else {
    all();
  }
  std::size_t total = 2 + 4;
  for (const Band& band : out) total += band.size;
  std::vector<unsigned char> stream = {0x78, 0x01};  // zlib: deflate, 32 KiB window, fastest
  stream.reserve(total);
  uLong adler = 1;
  for (const Band& band : out) {
    if (!band.ok) return {};
    stream.insert(stream.end(), band.deflated.get(), band.deflated.get() + band.size);
    adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.bytes));
  }
  for (int shift = 24; shift >= 0; shift -= 8) stream.push_back(static_cast<unsigned char>(adler >> shift));
  return stream;
}

bool write_png(const Image& image, std::FILE* f, int threads) {
  const std::vector<unsigned char> data = png_image_data(image, threads);
  if (data.empty()) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               image.alpha.empty() ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);  // signature and header
  // The image data, already compressed, in chunks of at most 1 MiB; then the end.
  constexpr std::size_t chunk = std::size_t{1} << 20;
  for (std::size_t at = 0; at < data.size(); at += chunk)
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), data.data() + at,
                    std::min(chunk, data.size() - at));
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
  png_destroy_write_struct(&png, &info);
  return true;
}

#else
// A build without libpng (the WebAssembly one: browsers encode PNG themselves).
bool write_png(const Image&, std::FILE*, int) { return false; }  // never called: write_image refuses first
#endif

bool write_ppm(const Image& image, std::FILE* f) {
  if (std::fprintf(f, "P6\n%d %d\n255\n", image.width, image.height) < 0) return false;
  return std::fwrite(image.rgb.data(), 1, image.rgb.size(), f) == image.rgb.size();
}

}  // namespace

bool is_image_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".png" || ext == ".ppm";
}

namespace {

// Writes through `body` to a temporary file beside `path`, then renames it into place.
template <class Body>
void write_atomically(const std::filesystem::path& path, const char* what, Body body) {
  const std::string file = path.string();
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError(file, "directory does not exist");
  std::string tmp;
  File f(platform::create_temporary(path, tmp));
  if (!f) throw InputError(file, "cannot write here (permission denied or read-only)");
  bool ok = body(f.get());
  ok = std::fflush(f.get()) == 0 && ok;
  f.reset();
  if (!ok || std::rename(tmp.c_str(), file.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(file, std::string("cannot write ") + what);
  }
  // A temporary file may be private to its owner; give it the usual permissions.
  std::filesystem::permissions(path,
                               std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                   std::filesystem::perms::group_read | std::filesystem::perms::others_read,
                               ec);
}

}  // namespace

Image to_bytes(const FloatImage& image) {
  Image out;
  out.width = image.width, out.height = image.height;
  out.rgb.resize(image.rgb.size());
  for (std::size_t i = 0; i < image.rgb.size(); ++i) {
    const float c = image.rgb[i];
    const float clamped = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;  // NaN gives 0
    out.rgb[i] = static_cast<std::uint8_t>(static_cast<int>(clamped * 255.0f + 0.5f));
  }
  return out;
}

namespace {

// The definition of srgb_byte, in double.
int srgb_formula(float linear) {
  const double c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0) : 0.0;  // NaN gives 0
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return static_cast<int>(s * 255.0 + 0.5);
}

// For each byte k in 1..255, the least float the formula gives k or more for
// (it is monotone): a byte is then the number of these at or below the color.
struct SrgbThresholds {
  float at[256];
  SrgbThresholds() {
    at[0] = -1.0f;
    for (int k = 1; k < 256; ++k) {
      float lo = 0.0f, hi = 1.0f;  // formula(lo) < k <= formula(hi)
      for (;;) {
        const float mid = lo + (hi - lo) / 2;
        if (mid <= lo || mid >= hi) break;  // adjacent floats
        if (srgb_formula(mid) >= k)
          hi = mid;
        else
          lo = mid;
      }
      at[k] = hi;
    }
  }
};

}  // namespace

std::uint8_t srgb_byte(float linear) noexcept {
  static const SrgbThresholds thresholds;
  if (!(linear > 0.0f)) return 0;  // NaN too
  const float* t = thresholds.at;
  return static_cast<std::uint8_t>(std::upper_bound(t + 1, t + 256, linear) - (t + 1));
}

Difference difference(const Image& a, const Image& b, int amplify) {
  if (a.width != b.width || a.height != b.height) throw InputError("", "images of different sizes");
  Difference d;
  d.image.width = a.width, d.image.height = a.height;
  d.image.rgb.resize(a.rgb.size());
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    bool differs = false;
    for (std::size_t c = 0; c < 3; ++c) {
      const int delta = std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c]));
      d.max = std::max(d.max, delta);
      differs = differs || delta != 0;
    }
    d.pixels += differs;
  }
  if (amplify <= 0) {
    amplify = 1;
    while (amplify < 64 && d.max * amplify * 2 <= 255) amplify *= 2;
  }
  d.amplify = amplify;
  for (std::size_t i = 0; i < a.rgb.size(); ++i)
    d.image.rgb[i] = static_cast<std::uint8_t>(std::min(255, std::abs(int(a.rgb[i]) - int(b.rgb[i])) * amplify));
  return d;
}

void write_image(const Image& image, const std::filesystem::path& path, int threads) {
  if (!is_image_path(path)) throw InputError(path.string(), "unknown image format (use .png or .ppm)");
  const bool png = lower_extension(path) == ".png";
  if (png && !GLINT_PNG) throw InputError(path.string(), "this build of glint writes no PNG (built without libpng): use .ppm");
  write_atomically(path, "image",
                   [&](std::FILE* f) { return png ? write_png(image, f, threads) : write_ppm(image, f); });
}

void write_image(const Image& image, std::FILE* stream, std::string_view format, const std::string& name, int threads) {
  const bool png = format == "png";
  if (!png && format != "ppm") throw InputError(name, "unknown image format (use png or ppm)");
  if (png && !GLINT_PNG) throw InputError(name, "this build of glint writes no PNG (built without libpng): use ppm");
  const bool ok = png ? write_png(image, stream, threads) : write_ppm(image, stream);
  if (!ok || std::fflush(stream) != 0) throw InputError(name, "cannot write the image");
}

void write_pfm(const FloatImage& image, const std::filesystem::path& path) {
  write_atomically(path, "image", [&](std::FILE* f) {
    // A negative scale says little-endian; rows go from the bottom up.
    if (std::fprintf(f, "PF\n%d %d\n-1.0\n", image.width, image.height) < 0) return false;
    const std::size_t row = static_cast<std::size_t>(image.width) * 3;
    for (int y = image.height - 1; y >= 0; --y)
      if (std::fwrite(image.pixel(0, y), sizeof(float), row, f) != row) return false;
    return true;
  });
}

FloatImage read_pfm(const std::filesystem::path& path) {
  const std::string file = path.string();
  File f(std::fopen(file.c_str(), "rb"));
  if (!f) throw InputError(file, "cannot open image");
  char kind[3] = {};
  FloatImage image;
  double scale = 0;
  if (std::fscanf(f.get(), "%2s %d %d %lf", kind, &image.width, &image.height, &scale) != 4 ||
      std::string(kind) != "PF" || image.width < 1 || image.height < 1 || image.width > (1 << 20) ||
      image.height > (1 << 20) || scale == 0 || std::fgetc(f.get()) == EOF)
    throw InputError(file, "not an RGB PFM image");
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = image.height - 1; y >= 0; --y)
    if (std::fread(image.pixel(0, y), sizeof(float), row, f.get()) != row) throw InputError(file, "truncated PFM");
  if (scale > 0)  // big-endian data
    for (float& v : image.rgb) {
      std::uint32_t u;
      std::memcpy(&u, &v, 4);
      u = (u >> 24) | ((u >> 8) & 0xFF00u) | ((u << 8) & 0xFF0000u) | (u << 24);
      std::memcpy(&v, &u, 4);
    }
  return image;
}

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  write_atomically(path, "file",
                   [&](std::FILE* f) { return std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size(); });
}

Image read_png(const std::filesystem::path& path) {
#if GLINT_PNG
  const std::string file = path.string();
  File f(std::fopen(file.c_str(), "rb"));
  if (!f) throw InputError(file, "cannot open image");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  Image image;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(file, "not a readable PNG");
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  const bool has_alpha = png_get_channels(png, info) == 4;
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  if (has_alpha) image.alpha.resize(static_cast<std::size_t>(image.width) * image.height);
  std::vector<std::uint8_t> rgba(has_alpha ? static_cast<std::size_t>(image.width) * 4 : 0);
  for (int y = 0; y < image.height; ++y) {
    if (!has_alpha) {
      png_read_row(png, image.pixel(0, y), nullptr);
      continue;
    }
    png_read_row(png, rgba.data(), nullptr);
    for (int x = 0; x < image.width; ++x) {
      std::memcpy(image.pixel(x, y), &rgba[4 * std::size_t(x)], 3);
      image.alpha[static_cast<std::size_t>(y) * image.width + x] = rgba[4 * std::size_t(x) + 3];
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
#else
  throw InputError(path.string(), "this build of glint reads no PNG (built without libpng)");
#endif
}

}  // namespace glint
