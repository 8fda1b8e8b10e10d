// Drawing with cairo, text in DejaVu Sans through FreeType: what the teaching
// tools share (contact sheets, plots, labels).
#pragma once

#include "glint/image.hpp"

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace glint::draw {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

// The font file: $GLINT_FONT, else DejaVu Sans from fonts-dejavu-core.
std::string font_path();

// A context on `surface` with DejaVu Sans selected. Throws InputError when
// the font cannot be loaded.
Context context(cairo_surface_t* surface);

// An RGB24 image surface of width x height filled with `rgb` (0xRRGGBB).
Surface blank(int width, int height, unsigned rgb);

// Copies `image` into the surface at (x, y), pixel for pixel.
void paint_image(cairo_surface_t* surface, const Image& image, int x, int y);

// The surface's pixels as an Image.
Image to_image(cairo_surface_t* surface);

// Where text is anchored relative to (x, y): its left, center or right end,
// with y the middle of its capital letters.
enum class Align { left, center, right };
void text(cairo_t* cr, std::string_view s, double x, double y, double size, Align align = Align::left);
double text_width(cairo_t* cr, std::string_view s, double size);
// The box of the ink that text() draws with the same arguments.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};
Box text_box(cairo_t* cr, std::string_view s, double x, double y, double size, Align align = Align::left);

void set_color(cairo_t* cr, unsigned rgb, double alpha = 1.0);

// The smallest of 1, 2, 5 x 10^k at least `x`: a step for an axis's ticks.
double nice_step(double x);

// Draws a width x height plot with `draw` and writes it to `path`: .svg as
// vectors, .png or .ppm as pixels. Throws InputError for another extension.
void write_plot(const std::filesystem::path& path, int width, int height, const std::function<void(cairo_t*)>& draw);

}  // namespace glint::draw
