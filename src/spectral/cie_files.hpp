// colord-data's spectral files (CGATS text: SPECTRAL_START_NM, SPECTRAL_END_NM,
// SPECTRAL_BANDS, then one line of values a set between BEGIN_DATA and
// END_DATA, each line led by its SAMPLE_ID where the file has one), and the
// CIE tables read from them.
#pragma once

#include "glint/spectral.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace glint::spectral_io {

// One file's sets of values on its evenly spaced wavelengths.
struct SpectralFile {
  float start_nm = 0, end_nm = 0;        // the first and last wavelength
  std::vector<std::string> names;        // each set's SAMPLE_ID, or empty
  std::vector<std::vector<float>> sets;  // SPECTRAL_BANDS values each

  // Set `i` as a Spectrum.
  Spectrum spectrum(std::size_t i) const;
};

// Parses a file's text; InputError names `file` and the line.
SpectralFile parse_spectral_file(const std::string& text, const std::string& file);

// The folder of colord-data's files: $GLINT_COLORD_DIR, else /usr/share/colord.
std::filesystem::path colord_dir();

// What spectral color needs, read once per folder: the CIE 1931 2° functions,
// D65 scaled to Y = 1, and Smits' seven basis spectra adjusted to sRGB and D65.
struct Tables {
  Spectrum x, y, z;
  Spectrum d65;
  std::array<Spectrum, 7> basis;  // white, cyan, magenta, yellow, red, green, blue
};
const Tables& tables();

// ∫ a(λ) b(λ) (x̄, ȳ, z̄)(λ) dλ / ∫ ȳ(λ) dλ by the trapezoid rule over the
// sampling's wavelengths, with the functions given (b null: 1).
Vec3 integrate_xyz(const Spectrum& x, const Spectrum& y, const Spectrum& z, const Spectrum& a, const Spectrum* b,
                   const SpectralSampling& sampling);

}  // namespace glint::spectral_io
