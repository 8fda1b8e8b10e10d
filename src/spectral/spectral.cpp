// Spectral color: spectra, their XYZ and sRGB, RGB made into spectra, and the
// lighting equation per wavelength.
#include "glint/spectral.hpp"

#include "spectral/cie_files.hpp"

#include <algorithm>
#include <array>

namespace glint {

float Spectrum::at(float wavelength) const noexcept {
  if (nm.empty()) return 0.0f;
  if (wavelength <= nm.front()) return value.front();
  if (wavelength >= nm.back()) return value.back();
  const std::size_t hi = static_cast<std::size_t>(std::upper_bound(nm.begin(), nm.end(), wavelength) - nm.begin());
  const std::size_t lo = hi - 1;
  const float t = (wavelength - nm[lo]) / (nm[hi] - nm[lo]);
  return value[lo] + t * (value[hi] - value[lo]);
}

std::string_view to_string(ColorMode mode) noexcept { return mode == ColorMode::spectral ? "spectral" : "rgb"; }

std::optional<ColorMode> color_mode_from_string(std::string_view name) noexcept {
  if (name == "rgb") return ColorMode::rgb;
  if (name == "spectral") return ColorMode::spectral;
  return std::nullopt;
}

namespace spectral_io {

// The sampling's wavelengths with their trapezoid weights.
template <class F>
void for_each_wavelength(const SpectralSampling& s, F&& f) {
  const int n = std::max(1, static_cast<int>((s.last - s.first) / s.step + 1e-3f) + 1);
  for (int i = 0; i < n; ++i) {
    const float nm = s.first + s.step * static_cast<float>(i);
    f(nm, (i == 0 || i == n - 1) && n > 1 ? 0.5 * s.step : double(s.step));
  }
}

Vec3 integrate_xyz(const Spectrum& x, const Spectrum& y, const Spectrum& z, const Spectrum& a, const Spectrum* b,
                   const SpectralSampling& sampling) {
  double sx = 0, sy = 0, sz = 0, norm = 0;
  for_each_wavelength(sampling, [&](float nm, double w) {
    const double v = double(a.at(nm)) * (b ? b->at(nm) : 1.0f) * w, yb = y.at(nm);
    sx += v * x.at(nm), sy += v * yb, sz += v * z.at(nm), norm += yb * w;
  });
  return Vec3(static_cast<float>(sx / norm), static_cast<float>(sy / norm), static_cast<float>(sz / norm));
}

}  // namespace spectral_io

using spectral_io::tables;

Vec3 spectrum_xyz(const Spectrum& light, const SpectralSampling& sampling) {
  const auto& t = tables();
  return spectral_io::integrate_xyz(t.x, t.y, t.z, light, nullptr, sampling);
}

Vec3 spectrum_xyz(const Spectrum& reflectance, const Spectrum& light, const SpectralSampling& sampling) {
  const auto& t = tables();
  return spectral_io::integrate_xyz(t.x, t.y, t.z, reflectance, &light, sampling);
}

Vec3 cie_1931(float nm) {
  const auto& t = tables();
  return {t.x.at(nm), t.y.at(nm), t.z.at(nm)};
}

Vec3 linear_srgb_from_xyz(Vec3 c) noexcept {
  // IEC 61966-2-1:1999, 5.2
  return {3.2406f * c.x - 1.5372f * c.y - 0.4986f * c.z, -0.9689f * c.x + 1.8758f * c.y + 0.0415f * c.z,
          0.0557f * c.x - 0.2040f * c.y + 1.0570f * c.z};
}

Spectrum reflectance_from_rgb(Vec3 rgb) {
  // Smits' decomposition: the smallest channel as white, the next as the
  // secondary of the two largest, the rest as the largest primary.
  enum { white, cyan, magenta, yellow, red, green, blue };
  const auto& basis = tables().basis;
  const float r = rgb.r, g = rgb.g, b = rgb.b;
  using Parts = std::array<std::pair<float, int>, 3>;
  Parts parts;
  if (r <= g && r <= b)
    parts = g <= b ? Parts{{{r, +white}, {g - r, +cyan}, {b - g, +blue}}}
                   : Parts{{{r, +white}, {b - r, +cyan}, {g - b, +green}}};
  else if (g <= r && g <= b)
    parts = r <= b ? Parts{{{g, +white}, {r - g, +magenta}, {b - r, +blue}}}
                   : Parts{{{g, +white}, {b - g, +magenta}, {r - b, +red}}};
  else
    parts = r <= g ? Parts{{{b, +white}, {r - b, +yellow}, {g - r, +green}}}
                   : Parts{{{b, +white}, {g - b, +yellow}, {r - g, +red}}};
  Spectrum s;
  s.nm = basis[white].nm;
  s.value.assign(s.nm.size(), 0.0f);
  for (const auto& [weight, k] : parts)
    for (std::size_t i = 0; i < s.value.size(); ++i) s.value[i] += weight * basis[k].value[i];
  return s;
}

Spectrum light_from_rgb(Vec3 rgb) {
  Spectrum s = reflectance_from_rgb(rgb);
  const Spectrum& d65 = tables().d65;
  for (std::size_t i = 0; i < s.nm.size(); ++i) s.value[i] *= d65.at(s.nm[i]);
  return s;
}

Vec3 rgb_of_reflectance(const Spectrum& reflectance, const SpectralSampling& sampling) {
  return linear_srgb_from_xyz(spectrum_xyz(reflectance, tables().d65, sampling));
}

Vec3 rgb_of_light(const Spectrum& light, const SpectralSampling& sampling) {
  return linear_srgb_from_xyz(spectrum_xyz(light, sampling));
}

namespace {

Spectrum reflectance_of(const std::optional<Spectrum>& given, const Color& c) {
  return given ? *given : reflectance_from_rgb(Vec3(c));
}
Spectrum light_of(const std::optional<Spectrum>& given, const Color& c) {
  return given ? *given : light_from_rgb(Vec3(c));
}

}  // namespace

MaterialSpectra full_spectra(const Material& m) {
  const MaterialSpectra none;
  const MaterialSpectra& s = m.spectra ? *m.spectra : none;
  // k_e is light the surface gives off; k_a, k_d, k_s are reflectances.
  return {light_of(s.emission, m.emission), reflectance_of(s.ambient, m.ambient), reflectance_of(s.diffuse, m.diffuse),
          reflectance_of(s.specular, m.specular)};
}

LightSpectra full_spectra(const Light& l) {
  const LightSpectra none;
  const LightSpectra& s = l.spectra ? *l.spectra : none;
  return {light_of(s.ambient, l.ambient), light_of(s.diffuse, l.diffuse), light_of(s.specular, l.specular)};
}

Spectrum ambient_spectrum(const LightModel& lm) {
  return lm.ambient_spectrum ? *lm.ambient_spectrum : light_from_rgb(Vec3(lm.ambient));
}

ShadeTerms shade_terms_spectral(IlluminationModel model, const Material& material, std::span<const Light> lights,
                                const LightModel& light_model, Vec3 position, Vec3 normal,
                                const SpectralSampling& sampling) {
  const auto& t = tables();
  const MaterialSpectra ms = full_spectra(material);
  std::vector<LightSpectra> ls;
  for (const Light& l : lights) ls.push_back(full_spectra(l));
  const Spectrum ga = ambient_spectrum(light_model);
  // At each wavelength, every color is one number: the equation on grey.
  const auto grey = [](float v, float alpha = 1.0f) { return Color(v, v, v, alpha); };
  Material m = material;
  m.spectra = nullptr;
  std::vector<Light> at(lights.begin(), lights.end());
  LightModel lm = light_model;
  lm.ambient_spectrum = nullptr;
  std::array<glm::dvec3, 4> xyz{};  // emission, ambient, diffuse, specular
  double norm = 0;
  spectral_io::for_each_wavelength(sampling, [&](float nm, double w) {
    m.emission = grey(ms.emission->at(nm)), m.ambient = grey(ms.ambient->at(nm), material.ambient.a);
    m.diffuse = grey(ms.diffuse->at(nm), material.diffuse.a), m.specular = grey(ms.specular->at(nm));
    for (std::size_t j = 0; j < at.size(); ++j) {
      at[j].spectra = nullptr;
      at[j].ambient = grey(ls[j].ambient->at(nm)), at[j].diffuse = grey(ls[j].diffuse->at(nm));
      at[j].specular = grey(ls[j].specular->at(nm));
    }
    lm.ambient = grey(ga.at(nm));
    const ShadeTerms terms = shade_terms(model, m, at, lm, position, normal);
    const glm::dvec3 cmf(t.x.at(nm), t.y.at(nm), t.z.at(nm));
    const float values[4] = {terms.emission.r, terms.ambient.r, terms.diffuse.r, terms.specular.r};
    for (int k = 0; k < 4; ++k) xyz[k] += double(values[k]) * w * cmf;
    norm += w * cmf.y;
  });
  const auto rgb = [&](int k) { return linear_srgb_from_xyz(Vec3(xyz[k] / norm)); };
  ShadeTerms out;
  out.emission = rgb(0), out.ambient = rgb(1), out.diffuse = rgb(2), out.specular = rgb(3);
  out.alpha = material.diffuse.a;
  return out;
}

SpectralLighting spectral_lighting(const Material& material, std::span<const Light> lights,
                                   const LightModel& light_model, const SpectralSampling& sampling) {
  const MaterialSpectra ms = full_spectra(material);
  const auto product = [&](const Spectrum& reflectance, const Spectrum& light) {
    const Vec3 c = linear_srgb_from_xyz(spectrum_xyz(reflectance, light, sampling));
    return Color(c, 1.0f);
  };
  SpectralLighting out;
  out.material = material;
  out.material.spectra = nullptr;
  out.material.emission = Color(linear_srgb_from_xyz(spectrum_xyz(*ms.emission, sampling)), 1.0f);
  out.material.ambient = {1.0f, 1.0f, 1.0f, material.ambient.a};
  out.material.diffuse = {1.0f, 1.0f, 1.0f, material.diffuse.a};
  out.material.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  out.light_model = light_model;
  out.light_model.ambient_spectrum = nullptr;
  out.light_model.ambient = product(*ms.ambient, ambient_spectrum(light_model));
  for (const Light& l : lights) {
    const LightSpectra s = full_spectra(l);
    Light k = l;
    k.spectra = nullptr;
    k.ambient = product(*ms.ambient, *s.ambient);
    k.diffuse = product(*ms.diffuse, *s.diffuse);
    k.specular = product(*ms.specular, *s.specular);
    out.lights.push_back(k);
  }
  return out;
}

}  // namespace glint
