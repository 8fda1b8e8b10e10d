#include "teach/canvas.hpp"

#include "glint/error.hpp"

#include <cairo-ft.h>
#include <cairo-svg.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace glint::draw {
namespace {

// The font, loaded once and kept for the life of the process: cairo caches
// scaled fonts past any one drawing, so the face must outlive them all.
struct Font {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  cairo_font_face_t* cairo = nullptr;
};

const Font& font() {
  static const Font loaded = [] {
    Font f;
    const std::string path = font_path();
    if (FT_Init_FreeType(&f.library) != 0) throw InputError(path, "cannot start FreeType");
    if (FT_New_Face(f.library, path.c_str(), 0, &f.face) != 0) {
      FT_Done_FreeType(f.library);
      throw InputError(path, "cannot load the font (install fonts-dejavu-core, or set GLINT_FONT to a TrueType font)");
    }
    f.cairo = cairo_ft_font_face_create_for_ft_face(f.face, 0);
    return f;
  }();
  return loaded;
}

}  // namespace

std::string font_path() {
  if (const char* env = std::getenv("GLINT_FONT"); env && *env) return env;
  return GLINT_DEFAULT_FONT;
}

Context context(cairo_surface_t* surface) {
  const Font& f = font();
  Context cr(cairo_create(surface));
  cairo_set_font_face(cr.get(), f.cairo);
  return cr;
}

Surface blank(int width, int height, unsigned rgb) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS) throw std::bad_alloc();
  Context cr(cairo_create(s.get()));
  set_color(cr.get(), rgb);
  cairo_paint(cr.get());
  return s;
}

void paint_image(cairo_surface_t* surface, const Image& image, int x, int y) {
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  for (int j = 0; j < image.height; ++j) {
    if (y + j < 0 || y + j >= h) continue;
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y + j) * stride);
    for (int i = 0; i < image.width; ++i) {
      if (x + i < 0 || x + i >= w) continue;
      const std::uint8_t* p = image.pixel(i, j);
      row[x + i] = (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(surface);
}

Image to_image(cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  Image image;
  image.width = cairo_image_surface_get_width(surface);
  image.height = cairo_image_surface_get_height(surface);
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int j = 0; j < image.height; ++j) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride);
    for (int i = 0; i < image.width; ++i) {
      std::uint8_t* p = image.pixel(i, j);
      p[0] = static_cast<std::uint8_t>(row[i] >> 16), p[1] = static_cast<std::uint8_t>(row[i] >> 8),
      p[2] = static_cast<std::uint8_t>(row[i]);
    }
  }
  return image;
}

double text_width(cairo_t* cr, std::string_view s, double size) {
  const std::string str(s);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, str.c_str(), &e);
  return e.x_advance;
}

void text(cairo_t* cr, std::string_view s, double x, double y, double size, Align align) {
  const std::string str(s);
  const double w = text_width(cr, s, size);
  const double left = align == Align::left ? x : align == Align::center ? x - w / 2 : x - w;
  cairo_move_to(cr, left, y + 0.36 * size);  // capitals are about 0.72 em tall in DejaVu Sans
  cairo_show_text(cr, str.c_str());
}

Box text_box(cairo_t* cr, std::string_view s, double x, double y, double size, Align align) {
  const std::string str(s);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, str.c_str(), &e);
  const double left = align == Align::left ? x : align == Align::center ? x - e.x_advance / 2 : x - e.x_advance;
  const double baseline = y + 0.36 * size;
  return {left + e.x_bearing, baseline + e.y_bearing, left + e.x_bearing + e.width, baseline + e.y_bearing + e.height};
}

void set_color(cairo_t* cr, unsigned rgb, double alpha) {
  cairo_set_source_rgba(cr, ((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0, alpha);
}

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

double nice_step(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x) return m * p;
  return 10 * p;
}

void write_plot(const std::filesystem::path& path, int width, int height, const std::function<void(cairo_t*)>& draw) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".svg") {
    std::string svg;
    {
      Surface surface(cairo_svg_surface_create_for_stream(append, &svg, width, height));
      Context cr = context(surface.get());
      draw(cr.get());
      cr.reset();
      cairo_surface_finish(surface.get());
    }
    write_file(path, svg);
  } else if (ext == ".png" || ext == ".ppm") {
    Surface surface = blank(width, height, 0xFFFFFF);
    Context cr = context(surface.get());
    draw(cr.get());
    cr.reset();
    write_image(to_image(surface.get()), path);
  } else {
    throw InputError(path.string(), "unknown plot format (use .svg or .png)");
  }
}

}  // namespace glint::draw
