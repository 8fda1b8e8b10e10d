// The lecture's wavelength slide for one object of a scene: its diffuse
// reflectance k_d(λ), each light's diffuse spectrum I_Ld,j(λ), their product
// (the diffuse light leaving the surface where N.L = 1, summed over the
// lights, without attenuation or spot factors) and the CIE 1931 functions,
// with the color the product makes beside the per-channel RGB one.
#pragma once

#include "glint/scene.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace glint {

struct SpectrumCurves {
  std::vector<float> nm;                   // 360, 365, ..., 830
  std::vector<float> reflectance;          // k_d(λ) of the object's front material
  std::vector<std::string> light_names;    // "light 0", ... (enabled lights only)
  std::vector<std::vector<float>> lights;  // I_Ld,j(λ)
  std::vector<float> product;              // k_d(λ) sum_j I_Ld,j(λ)
  std::vector<float> x, y, z;              // the CIE 1931 2° functions
  Vec3 spectral{0.0f};                     // linear sRGB of the product
  Vec3 rgb{0.0f};                          // k_d sum_j I_Ld,j per RGB channel, as OpenGL computes it
};

// The curves of `scene.objects[object]`. Throws InputError when there is no
// such object, or when the CIE tables cannot be read.
SpectrumCurves spectrum_curves(const Scene& scene, std::size_t object);

// The plot of spectrum_curves as SVG or PNG (by the extension).
void write_spectrum_plot(const SpectrumCurves& curves, const std::filesystem::path& path, int width = 900,
                         int height = 520);

}  // namespace glint
