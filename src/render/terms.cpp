#include "glint/terms.hpp"

#include <memory>

namespace glint {
namespace {

const Color black{0.0f, 0.0f, 0.0f, 1.0f};

// The material with only the colors `term` uses (spectra too: a color
// dropped is black at every wavelength).
Material keep(const Material& m, Term term) {
  Material out = m;
  MaterialSpectra spectra = m.spectra ? *m.spectra : MaterialSpectra{};
  if (term != Term::emission) out.emission = black, spectra.emission.reset();
  if (term != Term::global_ambient && term != Term::light_ambient)
    out.ambient = {0.0f, 0.0f, 0.0f, m.ambient.a}, spectra.ambient.reset();
  if (term != Term::diffuse) out.diffuse = {0.0f, 0.0f, 0.0f, m.diffuse.a}, spectra.diffuse.reset();
  if (term != Term::specular) out.specular = black, spectra.specular.reset();
  if (m.spectra) out.spectra = std::make_shared<const MaterialSpectra>(std::move(spectra));
  return out;
}

// A light without its ambient color.
void drop_ambient(Light& l) {
  l.ambient = black;
  if (!l.spectra) return;
  LightSpectra s = *l.spectra;
  s.ambient.reset();
  l.spectra = std::make_shared<const LightSpectra>(std::move(s));
}

}  // namespace

std::string_view to_string(Term term) noexcept {
  switch (term) {
    case Term::emission:
      return "emission";
    case Term::global_ambient:
      return "ambient-global";
    case Term::light_ambient:
      return "ambient-lights";
    case Term::diffuse:
      return "diffuse";
    case Term::specular:
      return "specular";
  }
  return "emission";
}

Scene scene_of_term(const Scene& scene, Term term) {
  Scene out = scene;
  out.background = black;
  for (Object& o : out.objects) {
    o.material = keep(o.material, term);
    o.back_material = keep(o.back_material, term);
    for (Material& m : o.run_materials) m = keep(m, term);
    for (Material& m : o.run_back_materials) m = keep(m, term);
    // Vertex colors stand for the ambient and diffuse colors: only in their terms.
    for (Object::ColorMaterial* cm : {&o.color_material, &o.back_color_material}) {
      if (term != Term::global_ambient && term != Term::light_ambient) cm->ambient = false;
      if (term != Term::diffuse) cm->diffuse = false;
    }
  }
  if (term == Term::global_ambient)
    for (SceneLight& l : out.lights) drop_ambient(l.light);
  if (term == Term::light_ambient) out.light_model.ambient = black, out.light_model.ambient_spectrum = nullptr;
  return out;
}

TermRenders render_terms(const Scene& scene, const RenderOptions& options) {
  TermRenders out;
  Renderer renderer;
  for (std::size_t t = 0; t < all_terms.size(); ++t) {
    const Scene only = scene_of_term(scene, all_terms[t]);
    out.terms[t] = renderer.render_unclamped(only, options);
    out.images[t] = renderer.render(only, options);
  }
  out.render = renderer.render(scene, options);

  // What is drawn: every material emitting white and nothing else, on black.
  Scene coverage = scene_of_term(scene, Term::emission);
  coverage.model = IlluminationModel::emissive;
  for (Object& o : coverage.objects) {
    o.material.emission = o.back_material.emission = {1.0f, 1.0f, 1.0f, 1.0f};
    o.material.spectra = o.back_material.spectra = nullptr;
    o.run_materials.clear(), o.run_back_materials.clear();
    o.color_material = o.back_color_material = {};
  }
  RenderOptions coverage_options = options;
  coverage_options.model.reset();
  coverage_options.shading = Shading::flat;
  // The covered fraction of each pixel: 0 or 1, or k/4 of 4 samples.
  const FloatImage drawn = renderer.render_unclamped(coverage, coverage_options);

  // The terms, and the background where (as much as) nothing is drawn.
  out.sum = out.terms[0];
  for (std::size_t i = 0; i < out.sum.rgb.size(); i += 3) {
    for (std::size_t t = 1; t < all_terms.size(); ++t)
      for (std::size_t c = 0; c < 3; ++c) out.sum.rgb[i + c] += out.terms[t].rgb[i + c];
    const float uncovered = 1.0f - drawn.rgb[i];
    for (std::size_t c = 0; c < 3; ++c) out.sum.rgb[i + c] += uncovered * scene.background[static_cast<int>(c)];
  }
  return out;
}

}  // namespace glint
