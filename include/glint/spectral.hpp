// Spectral color: the lecture's "ideal" calculation, the lighting equation on
// functions of wavelength, then CIE 1931 XYZ, then linear sRGB.
//
//   I(λ) = k_e(λ) + k_a(λ) I_La(λ)
//        + sum_j att_j spot_j [ k_a(λ) I_La,j(λ) + B_j ( k_d(λ) I_Ld,j(λ) (N.L_j) + k_s(λ) I_Ls,j(λ) f_s ) ]
//   X = ∫ I(λ) x̄(λ) dλ / ∫ ȳ(λ) dλ  (and Y, Z),   linear sRGB = M_IEC X
//
// The CIE tables are read from Debian's colord-data (/usr/share/colord, or
// $GLINT_COLORD_DIR) when first needed. Units: a light or emission spectrum
// of 1 at every wavelength (illuminant E) has Y = 1; the named illuminants
// are scaled to Y = 1; reflectances are plain factors (1 = white).
#pragma once

#include "glint/shading.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// A spectrum: linear between its knots, and beyond the first and last the
// nearest value (CIE 15:2004 §7.2.2, for data short of the range).
struct Spectrum {
  std::vector<float> nm;     // wavelengths, strictly increasing, at least one
  std::vector<float> value;  // the value at each

  // The value at `wavelength` nm.
  float at(float wavelength) const noexcept;
};

// The colors of a material or light given as spectra; a slot left empty
// takes the RGB color of the Material or Light, made into a spectrum
// (reflectance_from_rgb, light_from_rgb).
struct MaterialSpectra {
  std::optional<Spectrum> emission, ambient, diffuse, specular;
};
struct LightSpectra {
  std::optional<Spectrum> ambient, diffuse, specular;
};

// How colors are computed: per RGB channel (OpenGL's way), or per wavelength.
enum class ColorMode { rgb, spectral };
std::string_view to_string(ColorMode mode) noexcept;
std::optional<ColorMode> color_mode_from_string(std::string_view name) noexcept;

// The wavelengths the equation is evaluated at: first, first + step, ...,
// last. The default is the CIE 1931 table's own grid (5 nm over 360-830 nm),
// on which the tables are exact; finer steps interpolate them linearly.
struct SpectralSampling {
  float first = 360.0f, last = 830.0f, step = 5.0f;  // nm; step > 0
};

// The names "spectrum:NAME" may give: the CIE illuminants of colord-data
// (A, B, C, D50, D55, D65, D93, E, F1..F12) and the CIE test color samples
// TCS01..TCS15 (reflectances).
std::span<const std::string_view> spectrum_names() noexcept;

// A named spectrum (without "spectrum:"), illuminants scaled to Y = 1.
// Throws InputError naming the file when colord-data is missing or damaged,
// and for a name not in spectrum_names().
Spectrum named_spectrum(std::string_view name);

// CIE 1931 XYZ of a light spectrum, Y = 1 for illuminant E.
Vec3 spectrum_xyz(const Spectrum& light, const SpectralSampling& sampling = {});
// CIE 1931 XYZ of reflectance x light, wavelength by wavelength.
Vec3 spectrum_xyz(const Spectrum& reflectance, const Spectrum& light, const SpectralSampling& sampling = {});

// The CIE 1931 2° color matching functions x̄, ȳ, z̄ at `nm`.
Vec3 cie_1931(float nm);

// Linear sRGB from XYZ: the matrix of IEC 61966-2-1 (D65 white to (1,1,1)).
Vec3 linear_srgb_from_xyz(Vec3 xyz) noexcept;

// The spectrum standing for an RGB reflectance: Smits (1999), "An RGB-to-
// Spectrum Conversion for Reflectances" (Journal of Graphics Tools 4(4)),
// with its seven basis spectra adjusted so that each reproduces its sRGB
// color under D65 exactly (see docs/teaching.md); then
// rgb_of_reflectance(reflectance_from_rgb(c)) == c.
Spectrum reflectance_from_rgb(Vec3 rgb);
// The spectrum standing for an RGB light or emission: D65 filtered by
// reflectance_from_rgb(rgb); (1, 1, 1) is D65 itself.
Spectrum light_from_rgb(Vec3 rgb);

// The linear sRGB color of a reflectance lit by D65, and of a light.
Vec3 rgb_of_reflectance(const Spectrum& reflectance, const SpectralSampling& sampling = {});
Vec3 rgb_of_light(const Spectrum& light, const SpectralSampling& sampling = {});

// A material's or light's spectra, every slot filled (from the RGB color where
// no spectrum is given).
MaterialSpectra full_spectra(const Material& material);
LightSpectra full_spectra(const Light& light);
Spectrum ambient_spectrum(const LightModel& light_model);

// The lighting equation per wavelength (shade_terms at each one), each term
// then integrated to XYZ and made linear sRGB. The definition of spectral
// color.
ShadeTerms shade_terms_spectral(IlluminationModel model, const Material& material, std::span<const Light> lights,
                                const LightModel& light_model, Vec3 position, Vec3 normal,
                                const SpectralSampling& sampling = {});

// The same equation with the integrals done once: the factors att_j, spot_j,
// B_j, N.L_j and f_s do not depend on λ, so each term's XYZ is one of them
// times ∫ k(λ) I(λ) x̄(λ) dλ. The RGB material (emission, and 1 for k_a, k_d,
// k_s), light model and lights returned hold those integrals as linear sRGB:
// shade_terms with them gives shade_terms_spectral's result for any point.
struct SpectralLighting {
  Material material;
  LightModel light_model;
  std::vector<Light> lights;
};
SpectralLighting spectral_lighting(const Material& material, std::span<const Light> lights,
                                   const LightModel& light_model, const SpectralSampling& sampling = {});

}  // namespace glint
