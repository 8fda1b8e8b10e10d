#include "glint/teach/spectrum_plot.hpp"

#include "glint/error.hpp"
#include "glint/render.hpp"

#include "teach/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace glint {
namespace {

constexpr unsigned ink = 0x202020, grid = 0xd0d0d0;
constexpr unsigned light_colors[] = {0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22};

unsigned swatch(Vec3 linear) {
  // sRGB's transfer function (IEC 61966-2-1) for the swatch on screen.
  const auto encode = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    const float v = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<unsigned>(std::lround(v * 255.0f));
  };
  return encode(linear.r) << 16 | encode(linear.g) << 8 | encode(linear.b);
}

std::string triple(Vec3 c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", double(c.r), double(c.g), double(c.b));
  return buf;
}

void curve(cairo_t* cr, const std::vector<float>& nm, const std::vector<float>& v, double x0, double y0, double w,
           double h, double top, unsigned color, double width, bool dashed) {
  const auto px = [&](float l) { return x0 + w * (l - nm.front()) / (nm.back() - nm.front()); };
  const auto py = [&](float y) { return y0 + h - h * std::clamp(double(y) / top, -0.05, 1.05); };
  if (dashed) {
    const double dash[] = {5, 4};
    cairo_set_dash(cr, dash, 2, 0);
  }
  draw::set_color(cr, color);
  cairo_set_line_width(cr, width);
  for (std::size_t i = 0; i < nm.size(); ++i) (i ? cairo_line_to : cairo_move_to)(cr, px(nm[i]), py(v[i]));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void draw_plot(cairo_t* cr, const SpectrumCurves& c, int width, int height) {
  draw::set_color(cr, 0xFFFFFF);
  cairo_paint(cr);
  const double legend_w = 250, x0 = 60, y0 = 50, w = width - legend_w - x0 - 20, h = height - y0 - 60;
  double top = 0;
  const auto grow = [&](const std::vector<float>& v) {
    for (float f : v) top = std::max(top, double(f));
  };
  grow(c.reflectance), grow(c.product), grow(c.x), grow(c.y), grow(c.z);
  for (const auto& l : c.lights) grow(l);
  if (!(top > 0)) top = 1;
  const double step = draw::nice_step(top / 5);
  top = std::ceil(top / step - 1e-9) * step;

  cairo_set_line_width(cr, 1);
  for (double v = 0; v <= top + 1e-9; v += step) {
    draw::set_color(cr, grid);
    const double y = y0 + h - h * v / top;
    cairo_move_to(cr, x0, y), cairo_line_to(cr, x0 + w, y), cairo_stroke(cr);
    draw::set_color(cr, ink);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    draw::text(cr, buf, x0 - 8, y, 12, draw::Align::right);
  }
  for (int nm = 400; nm <= 800; nm += 50) {
    const double x = x0 + w * (double(nm) - c.nm.front()) / (c.nm.back() - c.nm.front());
    draw::set_color(cr, grid);
    cairo_move_to(cr, x, y0), cairo_line_to(cr, x, y0 + h), cairo_stroke(cr);
    draw::set_color(cr, ink);
    draw::text(cr, std::to_string(nm), x, y0 + h + 16, 12, draw::Align::center);
  }
  draw::text(cr, "wavelength λ (nm)", x0 + w / 2, y0 + h + 38, 13, draw::Align::center);

  curve(cr, c.nm, c.x, x0, y0, w, h, top, 0xd62728, 1.2, true);
  curve(cr, c.nm, c.y, x0, y0, w, h, top, 0x2ca02c, 1.2, true);
  curve(cr, c.nm, c.z, x0, y0, w, h, top, 0x1f77b4, 1.2, true);
  for (std::size_t j = 0; j < c.lights.size(); ++j)
    curve(cr, c.nm, c.lights[j], x0, y0, w, h, top, light_colors[j % std::size(light_colors)], 2.0, false);
  curve(cr, c.nm, c.reflectance, x0, y0, w, h, top, 0x404040, 2.4, false);
  curve(cr, c.nm, c.product, x0, y0, w, h, top, 0x000000, 3.2, false);

  draw::set_color(cr, ink);
  draw::text(cr, "the diffuse term per wavelength: k_d(λ) · Σ_j I_Ld,j(λ), and the CIE 1931 functions", 20, 22, 16);
  const double lx = width - legend_w + 10;
  double ly = 70;
  const auto entry = [&](unsigned color, const std::string& label, double line, bool dashed) {
    if (dashed) {
      const double dash[] = {5, 4};
      cairo_set_dash(cr, dash, 2, 0);
    }
    draw::set_color(cr, color);
    cairo_set_line_width(cr, line);
    cairo_move_to(cr, lx, ly), cairo_line_to(cr, lx + 28, ly), cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    draw::set_color(cr, ink);
    draw::text(cr, label, lx + 36, ly, 13);
    ly += 24;
  };
  entry(0x404040, "k_d(λ), reflectance", 2.4, false);
  for (std::size_t j = 0; j < c.lights.size(); ++j)
    entry(light_colors[j % std::size(light_colors)], "I_Ld(λ), " + c.light_names[j], 2.0, false);
  entry(0x000000, "product (N·L = 1)", 3.2, false);
  entry(0xd62728, "x̄(λ)", 1.2, true);
  entry(0x2ca02c, "ȳ(λ)", 1.2, true);
  entry(0x1f77b4, "z̄(λ)", 1.2, true);
  ly += 10;
  for (const auto& [label, color] : {std::pair{"per wavelength", c.spectral}, std::pair{"per RGB channel", c.rgb}}) {
    draw::set_color(cr, swatch(color));
    cairo_rectangle(cr, lx, ly - 12, 40, 32);
    cairo_fill(cr);
    draw::set_color(cr, ink);
    draw::text(cr, label, lx + 50, ly - 2, 13);
    draw::text(cr, triple(color), lx + 50, ly + 14, 11);
    ly += 44;
  }
}

}  // namespace

SpectrumCurves spectrum_curves(const Scene& scene, std::size_t object) {
  if (object >= scene.objects.size())
    throw InputError("", "no object " + std::to_string(object) + ": the scene has " +
                             std::to_string(scene.objects.size()) + " objects");
  const Material& m = scene.objects[object].material;
  const MaterialSpectra ms = full_spectra(m);
  SpectrumCurves c;
  std::vector<Spectrum> lights;
  Vec3 rgb_sum(0.0f);
  for (std::size_t j = 0; j < scene.lights.size(); ++j) {
    if (!scene.lights[j].light.enabled) continue;
    const Light l = with_intensity(scene.lights[j].light, scene.lights[j].intensity);
    lights.push_back(*full_spectra(l).diffuse);
    c.light_names.push_back("light " + std::to_string(j));
    rgb_sum += Vec3(l.diffuse);
  }
  c.lights.resize(lights.size());
  Spectrum product;
  for (float nm = 360.0f; nm <= 830.0f + 1e-3f; nm += 5.0f) {
    c.nm.push_back(nm);
    const float k = ms.diffuse->at(nm);
    c.reflectance.push_back(k);
    float sum = 0;
    for (std::size_t j = 0; j < lights.size(); ++j) c.lights[j].push_back(lights[j].at(nm)), sum += lights[j].at(nm);
    c.product.push_back(k * sum);
    product.nm.push_back(nm), product.value.push_back(k * sum);
    const Vec3 cmf = cie_1931(nm);
    c.x.push_back(cmf.x), c.y.push_back(cmf.y), c.z.push_back(cmf.z);
  }
  c.spectral = lights.empty() ? Vec3(0.0f) : linear_srgb_from_xyz(spectrum_xyz(product));
  c.rgb = Vec3(m.diffuse) * rgb_sum;
  return c;
}

void write_spectrum_plot(const SpectrumCurves& curves, const std::filesystem::path& path, int width, int height) {
  draw::write_plot(path, width, height, [&](cairo_t* cr) { draw_plot(cr, curves, width, height); });
}

}  // namespace glint
