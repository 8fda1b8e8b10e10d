#include "glint/teach/lobe.hpp"

#include "teach/canvas.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace glint {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr unsigned palette[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x17becf};
constexpr unsigned ink = 0x202020, grid = 0xd0d0d0;

Material lobe_material(const Lobe& lobe) {
  Material m;
  m.diffuse = {lobe.kd, lobe.kd, lobe.kd, 1.0f};
  m.specular = {lobe.ks, lobe.ks, lobe.ks, 1.0f};
  m.shininess = lobe.ns;
  return m;
}

std::string number(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

// The plot's labels, each drawn where it overlaps none drawn before it: at
// the first of its candidate places (where it was asked for, then each nudge
// from there, then steps up and down) that is free and inside the plot.
class Labels {
 public:
  Labels(cairo_t* cr, int width, int height, std::vector<PlotLabel>* out)
      : cr_(cr), width_(width), height_(height), out_(out) {}

  void put(const std::string& s, double x, double y, double size, draw::Align align = draw::Align::left,
           std::vector<std::pair<double, double>> nudges = {}) {
    nudges.insert(nudges.begin(), {0.0, 0.0});
    for (int k = 1; k <= 12; ++k)
      for (double sign : {1.0, -1.0}) nudges.push_back({0.0, sign * k * 0.6 * size});
    // Where none is free: where it was asked for.
    double at_x = x, at_y = y;
    draw::Box box = draw::text_box(cr_, s, x, y, size, align);
    for (const auto& [dx, dy] : nudges) {
      const draw::Box b = draw::text_box(cr_, s, x + dx, y + dy, size, align);
      const bool inside = b.x0 >= 0 && b.y0 >= 0 && b.x1 <= width_ && b.y1 <= height_;
      if (inside && std::none_of(placed_.begin(), placed_.end(), [&](const draw::Box& p) { return p.overlaps(b); })) {
        at_x = x + dx, at_y = y + dy, box = b;
        break;
      }
    }
    draw::text(cr_, s, at_x, at_y, size, align);
    placed_.push_back(box);
    if (out_) out_->push_back({s, box.x0, box.y0, box.x1, box.y1});
  }

 private:
  cairo_t* cr_;
  int width_, height_;
  std::vector<PlotLabel>* out_;
  std::vector<draw::Box> placed_;
};

// An arrow from the plot's origin along the angle `theta` (degrees from N), `length` pixels.
void arrow(cairo_t* cr, Labels& labels, double cx, double cy, double theta, double length, const std::string& label,
           bool dashed) {
  const double a = theta * pi / 180, dx = std::sin(a), dy = -std::cos(a);
  const double ex = cx + dx * length, ey = cy + dy * length;
  if (dashed) {
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
  }
  cairo_move_to(cr, cx, cy);
  cairo_line_to(cr, ex, ey);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  const double head = 10, spread = 0.4;
  for (double s : {-spread, spread}) {
    cairo_move_to(cr, ex, ey);
    cairo_line_to(cr, ex - head * (dx * std::cos(s) - dy * std::sin(s)),
                  ey - head * (dx * std::sin(s) + dy * std::cos(s)));
  }
  cairo_stroke(cr);
  // Taken further out along the arrow, then to either side, where it would cover another label.
  std::vector<std::pair<double, double>> nudges;
  for (int k = 1; k <= 4; ++k) nudges.push_back({dx * 16 * k, dy * 16 * k});
  for (int k = 1; k <= 4; ++k) nudges.push_back({-dy * 30 * k, dx * 30 * k}), nudges.push_back({dy * 30 * k, -dx * 30 * k});
  labels.put(label, ex + dx * 16, ey + dy * 12, 15, draw::Align::center, nudges);
}

void draw_plot(cairo_t* cr, std::span<const Lobe> lobes, int width, int height, std::vector<PlotLabel>* placed) {
  Labels labels(cr, width, height, placed);
  draw::set_color(cr, 0xFFFFFF);
  cairo_paint(cr);
  // The polar plot: origin on the surface line, the upper half-plane above it.
  const double legend_w = 0.36 * width;
  const double radius = std::max(20.0, std::min((width - legend_w) / 2 - 70, height - 130.0));
  const double cx = 70 + radius, cy = std::max(70 + radius, (height + radius) / 2 + 20);
  constexpr int samples = 721;  // every quarter degree
  double fmax = 0;
  std::vector<std::vector<double>> values(lobes.size());
  for (std::size_t l = 0; l < lobes.size(); ++l)
    for (int k = 0; k < samples; ++k) {
      const float theta = -90.0f + 180.0f * static_cast<float>(k) / (samples - 1);
      values[l].push_back(lobe_value(lobes[l], theta));
      fmax = std::max(fmax, values[l].back());
    }
  if (!(fmax > 0)) fmax = 1;
  const double step = draw::nice_step(fmax / 4), top = std::ceil(fmax / step - 1e-9) * step;
  const double scale = radius / top;

  // Grid: rings of equal f_r, spokes every 30 degrees.
  cairo_set_line_width(cr, 1);
  draw::set_color(cr, grid);
  for (double r = step; r <= top + 1e-9; r += step) {
    cairo_arc(cr, cx, cy, r * scale, pi, 2 * pi);
    cairo_stroke(cr);
  }
  for (int deg = -90; deg <= 90; deg += 30) {
    const double a = deg * pi / 180;
    cairo_move_to(cr, cx, cy);
    cairo_line_to(cr, cx + radius * std::sin(a), cy - radius * std::cos(a));
    cairo_stroke(cr);
  }
  draw::set_color(cr, ink);
  // Title first: everything else keeps clear of it.
  std::vector<float> angles;
  for (const Lobe& l : lobes)
    if (std::find(angles.begin(), angles.end(), l.theta_in) == angles.end()) angles.push_back(l.theta_in);
  std::string title = "BRDF f_r(ω_in, ω_out) in the plane of incidence, ω_in fixed";
  if (angles.size() == 1) title += " at θ_in = " + number(angles[0]) + "°";
  labels.put(title, 20, 22, std::min(17.0, 17 * (width - 28) / draw::text_width(cr, title, 17)));
  for (int deg = -90; deg <= 90; deg += 30) {
    const double a = deg * pi / 180;
    labels.put(std::to_string(deg) + "°", cx + (radius + 18) * std::sin(a), cy - (radius + 14) * std::cos(a), 13,
               deg < 0   ? draw::Align::right
               : deg > 0 ? draw::Align::left
                         : draw::Align::center);
  }
  for (double r = step; r <= top + 1e-9; r += step)
    labels.put(number(static_cast<float>(r)), cx + r * scale, cy + 14, 12, draw::Align::center, {{0, 12}});
  labels.put("f_r", cx + radius + 8, cy + 14, 12, draw::Align::left, {{16, 0}, {24, 0}, {8, 14}, {32, 0}});
  // The surface.
  cairo_set_line_width(cr, 2.5);
  cairo_move_to(cr, cx - radius - 10, cy);
  cairo_line_to(cr, cx + radius + 10, cy);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1);
  for (double x = cx - radius - 10; x < cx + radius + 10; x += 12) {
    cairo_move_to(cr, x + 8, cy);
    cairo_line_to(cr, x, cy + 8);
  }
  cairo_stroke(cr);

  // The lobes: filled lightly, outlined.
  for (std::size_t l = 0; l < lobes.size(); ++l) {
    const unsigned color = palette[l % std::size(palette)];
    cairo_move_to(cr, cx, cy);
    for (int k = 0; k < samples; ++k) {
      const double a = (-90.0 + 180.0 * k / (samples - 1)) * pi / 180, r = values[l][k] * scale;
      cairo_line_to(cr, cx + r * std::sin(a), cy - r * std::cos(a));
    }
    cairo_close_path(cr);
    draw::set_color(cr, color, 0.10);
    cairo_fill_preserve(cr);
    draw::set_color(cr, color);
    cairo_set_line_width(cr, 2.2);
    cairo_stroke(cr);
  }

  // N, w_in and the mirror direction of each distinct theta_in.
  cairo_set_line_width(cr, 1.6);
  draw::set_color(cr, ink);
  arrow(cr, labels, cx, cy, 0, radius * 0.85, "N", false);
  for (float t : angles) {
    draw::set_color(cr, 0xB8860B);
    arrow(cr, labels, cx, cy, -t, radius * 0.92, angles.size() > 1 ? "ω_in " + number(t) + "°" : "ω_in", false);
    draw::set_color(cr, 0x606060);
    arrow(cr, labels, cx, cy, t, radius * 0.92, "mirror", true);
  }

  // The legend.
  draw::set_color(cr, ink);
  // As large as fits (14 px type, 26 px a line at most): every entry and the
  // formula inside the legend's column, the formula's line under the last.
  const double lx = width - legend_w + 10, ly = 60;
  const std::string formula = "radius: f_r = B [k_d (N·L) + k_s f_s]";
  double size = 14;
  for (const Lobe& l : lobes)
    size = std::min(size, 14 * (width - lx - 44) / draw::text_width(cr, lobe_label(l, lobes), 14));
  size = std::min({size, 12 * (width - lx - 4) / draw::text_width(cr, formula, 12) * 14 / 12,
                   14 * (height - ly - 8) / (26.0 * static_cast<double>(lobes.size()) + 16)});
  const double line = 26 * size / 14;
  for (std::size_t l = 0; l < lobes.size(); ++l) {
    const double y = ly + line * static_cast<double>(l);
    draw::set_color(cr, palette[l % std::size(palette)]);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, lx, y);
    cairo_line_to(cr, lx + 28, y);
    cairo_stroke(cr);
    draw::set_color(cr, ink);
    labels.put(lobe_label(lobes[l], lobes), lx + 36, y, size);
  }
  labels.put(formula, lx, ly + line * static_cast<double>(lobes.size()) + 10 * size / 14, size * 12 / 14);
}

}  // namespace

std::string lobe_label(const Lobe& lobe, std::span<const Lobe> together) {
  const bool all = together.size() < 2;
  auto differs = [&](auto field) {
    return all || std::any_of(together.begin(), together.end(), [&](const Lobe& o) { return field(o) != field(lobe); });
  };
  std::string s;
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : "  ") + part; };
  if (differs([](const Lobe& l) { return l.model; }))
    add(lobe.model == IlluminationModel::phong     ? "Phong"
        : lobe.model == IlluminationModel::lambert ? "Lambert"
                                                   : "Blinn-Phong");
  if (differs([](const Lobe& l) { return l.kd; })) add("k_d " + number(lobe.kd));
  if (differs([](const Lobe& l) { return l.ks; })) add("k_s " + number(lobe.ks));
  if (differs([](const Lobe& l) { return l.ns; })) add("n_s " + number(lobe.ns));
  if (differs([](const Lobe& l) { return l.theta_in; })) add("θ_in " + number(lobe.theta_in) + "°");
  return s.empty() ? "lobe" : s;
}

Vec3 lobe_w_in(const Lobe& lobe) {
  const float a = glm::radians(lobe.theta_in);
  return {-std::sin(a), std::cos(a), 0.0f};
}

Vec3 lobe_w_out(float theta_out) {
  const float a = glm::radians(theta_out);
  return {std::sin(a), std::cos(a), 0.0f};
}

float lobe_value(const Lobe& lobe, Vec3 w_out) {
  return brdf(lobe.model, lobe_material(lobe), Vec3(0.0f, 1.0f, 0.0f), lobe_w_in(lobe), w_out).r;
}

float lobe_value(const Lobe& lobe, float theta_out) { return lobe_value(lobe, lobe_w_out(theta_out)); }

void write_lobe_plot(std::span<const Lobe> lobes, const std::filesystem::path& path, int width, int height) {
  draw::write_plot(path, width, height, [&](cairo_t* cr) { draw_plot(cr, lobes, width, height, nullptr); });
}

std::vector<PlotLabel> lobe_plot_labels(std::span<const Lobe> lobes, int width, int height) {
  std::vector<PlotLabel> out;
  draw::Surface surface = draw::blank(width, height, 0xFFFFFF);
  draw::Context cr = draw::context(surface.get());
  draw_plot(cr.get(), lobes, width, height, &out);
  return out;
}

Mesh lobe_mesh(const Lobe& lobe, int rings, int segments) {
  rings = std::max(rings, 2), segments = std::max(segments, 3);
  Mesh mesh;
  auto point = [&](float polar, float azimuth) {
    const Vec3 w(std::sin(polar) * std::cos(azimuth), std::cos(polar), std::sin(polar) * std::sin(azimuth));
    return lobe_value(lobe, w) * w;
  };
  mesh.positions.push_back(point(0.0f, 0.0f));  // the pole, along N
  for (int k = 1; k <= rings; ++k)
    for (int s = 0; s < segments; ++s)
      mesh.positions.push_back(
          point(static_cast<float>(pi / 2 * k / rings), static_cast<float>(2 * pi * s / segments)));
  auto at = [&](int k, int s) { return static_cast<std::uint32_t>(1 + (k - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) mesh.indices.insert(mesh.indices.end(), {0u, at(1, s + 1), at(1, s)});
  for (int k = 1; k < rings; ++k)
    for (int s = 0; s < segments; ++s)
      mesh.indices.insert(mesh.indices.end(),
                          {at(k, s), at(k, s + 1), at(k + 1, s + 1), at(k, s), at(k + 1, s + 1), at(k + 1, s)});
  compute_smooth_normals(mesh);
  // Outward: the surface encloses the origin, so normals point away from it.
  double outward = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) outward += glm::dot(mesh.positions[v], mesh.normals[v]);
  if (outward < 0) {
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    for (Vec3& n : mesh.normals) n = -n;
  }
  return mesh;
}

Scene lobe_scene(const Lobe& lobe, int width, int height) {
  Scene scene;
  scene.width = width, scene.height = height;
  scene.background = {1.0f, 1.0f, 1.0f, 1.0f};
  scene.shading = Shading::phong;
  scene.light_model.ambient = {0.25f, 0.25f, 0.25f, 1.0f};
  scene.light_model.two_sided = true;
  auto mesh = std::make_shared<const Mesh>(lobe_mesh(lobe));
  float extent = 0;
  for (const Vec3& p : mesh->positions) extent = std::max(extent, glm::length(p));
  if (!(extent > 0)) extent = 1;

  Object surface;
  surface.mesh = mesh;
  surface.material.ambient = surface.material.diffuse = {0.25f, 0.45f, 0.85f, 1.0f};
  surface.material.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  surface.material.shininess = 40;
  surface.back_material = surface.material;
  scene.objects.push_back(surface);

  // Rods along N (white) and w_in (gold): cylinders about z turned onto +y, then tilted.
  const float rod = 1.25f * extent;
  auto add_rod = [&](float tilt, Color color) {
    Object o;
    o.mesh = std::make_shared<const Mesh>(make_cylinder(0.012f * extent, rod, 24, true));
    o.material.ambient = o.material.diffuse = color;
    o.back_material = o.material;
    o.transform = {{TransformStep::Kind::rotate, {tilt, 0, 0, 1}},
                   {TransformStep::Kind::translate, {0, rod / 2, 0}},
                   {TransformStep::Kind::rotate, {-90, 1, 0, 0}}};
    scene.objects.push_back(o);
  };
  add_rod(0.0f, {0.9f, 0.9f, 0.9f, 1.0f});
  add_rod(lobe.theta_in, {0.95f, 0.7f, 0.1f, 1.0f});
  // The surface the light falls on, a little below the lobe's rim.
  Object floor;
  floor.mesh = std::make_shared<const Mesh>(make_plane(3.0f * extent, 1));
  floor.material.ambient = floor.material.diffuse = {0.7f, 0.7f, 0.7f, 1.0f};
  floor.back_material = floor.material;
  floor.transform = {{TransformStep::Kind::translate, {0, -0.004f * extent, 0}},
                     {TransformStep::Kind::rotate, {-90, 1, 0, 0}}};
  scene.objects.push_back(floor);

  const Vec3 target(0.0f, 0.35f * extent, 0.0f);
  scene.camera.target = target;
  scene.camera.eye = target + 2.9f * extent * glm::normalize(Vec3(0.45f, 0.55f, 1.0f));
  scene.camera.up = {0.0f, 1.0f, 0.0f};
  scene.camera.fovy = 40.0f;
  scene.camera.near_plane = 0.05f * extent;
  scene.camera.far_plane = 20.0f * extent;
  SceneLight key, fill;
  key.light.position = {0.4f, 1.0f, 0.8f, 0.0f};
  key.light.diffuse = {0.75f, 0.75f, 0.75f, 1.0f};
  fill.light.position = {-0.8f, 0.3f, 0.5f, 0.0f};
  fill.light.diffuse = {0.3f, 0.3f, 0.3f, 1.0f};
  fill.light.specular = {0.0f, 0.0f, 0.0f, 1.0f};
  scene.lights = {key, fill};
  return scene;
}

LobePeak lobe_peak(const Lobe& lobe, int steps) {
  const auto angle = [&](int k) { return -90.0f + 180.0f * static_cast<float>(k) / static_cast<float>(steps); };
  std::vector<float> v(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) v[static_cast<std::size_t>(k)] = lobe_value(lobe, angle(k));
  const auto [least, most] = std::minmax_element(v.begin(), v.end());
  LobePeak peak{0.0f, *most};
  // Values this close to the largest are float rounding of one flat top:
  // the peak is the middle of the run of them around the first largest.
  const float near = 1e-6f * std::max(*most, 1e-30f);
  peak.flat = *most - *least <= near;
  if (peak.flat) return peak;
  std::size_t first = static_cast<std::size_t>(most - v.begin()), last = first;
  while (first > 0 && v[first - 1] >= *most - near) --first;
  while (last + 1 < v.size() && v[last + 1] >= *most - near) ++last;
  peak.theta_out = 0.5f * (angle(static_cast<int>(first)) + angle(static_cast<int>(last))) + 0.0f;  // + 0: never -0
  return peak;
}

}  // namespace glint
