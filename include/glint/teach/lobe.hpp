// The lecture's BRDF plot: f_r(w_in, w_out) with w_in held constant, as a
// polar plot in the plane of incidence (SVG or PNG) or as a 3D surface
// rendered by glint itself.
#pragma once

#include "glint/render.hpp"

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace glint {

// One lobe: f_r = B [k_d (N.L) + k_s f_s], gray (the same in every channel).
struct Lobe {
  IlluminationModel model = IlluminationModel::blinn_phong;  // lambert, blinn_phong or phong
  float kd = 0.5f;                                           // k_d
  float ks = 0.5f;                                           // k_s
  float ns = 10.0f;                                          // n_s
  float theta_in = 45.0f;  // degrees between N and w_in, [0, 90); the light lies on the plot's left
};

// "Blinn-Phong  k_d 0.5  k_s 0.5  n_s 10  θ_in 45°", naming only what differs
// among the lobes shown `together` (everything, when there are fewer than two).
std::string lobe_label(const Lobe& lobe, std::span<const Lobe> together = {});

// w_in, and w_out at `theta_out` degrees from N in the plane of incidence
// (positive towards the mirror side), with N = +y and the plane z = 0.
Vec3 lobe_w_in(const Lobe& lobe);
Vec3 lobe_w_out(float theta_out);

// f_r at w_out in any direction above the surface (glint::brdf).
float lobe_value(const Lobe& lobe, Vec3 w_out);

// f_r in the plane of incidence at theta_out in [-90, 90] degrees.
float lobe_value(const Lobe& lobe, float theta_out);

// Where f_r in the plane of incidence is largest, and its value there.
struct LobePeak {
  float theta_out = 0;  // degrees from N, [-90, 90] (never -0); 0 for a flat lobe
  float value = 0;      // f_r there
  bool flat = false;    // f_r is the same in every direction (n_s 0, Lambert): no peak
};
// Searched at `steps` + 1 evenly spaced angles over [-90, 90] (0.025 degrees
// apart by default); the first of equal values wins.
LobePeak lobe_peak(const Lobe& lobe, int steps = 7200);

// The plot as SVG (vector) or PNG (anti-aliased), chosen by the extension of
// `path`: each lobe's curve r = f_r(theta_out) over the half-plane above the
// surface, N, w_in and the mirror direction marked, a polar grid and a legend.
// Throws InputError for another extension or an unwritable path.
void write_lobe_plot(std::span<const Lobe> lobes, const std::filesystem::path& path, int width = 900, int height = 460);

// A label of the plot and the box of its ink, in pixels from the top left.
// No two labels of a plot overlap.
struct PlotLabel {
  std::string text;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
// The labels write_lobe_plot draws for the same lobes and size, where it draws them.
std::vector<PlotLabel> lobe_plot_labels(std::span<const Lobe> lobes, int width = 900, int height = 460);

// The lobe as a surface: the point f_r(w_out) w_out for w_out over the upper
// hemisphere (N = +y, w_in in the plane z = 0, as above), `rings` from N to
// the horizon and `segments` around; normals outward.
Mesh lobe_mesh(const Lobe& lobe, int rings = 90, int segments = 180);

// A scene showing lobe_mesh with N and w_in as rods, ready to render.
Scene lobe_scene(const Lobe& lobe, int width, int height);

}  // namespace glint
