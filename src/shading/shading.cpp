#include "glint/shading.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace glint {

std::string_view to_string(IlluminationModel model) noexcept {
  switch (model) {
    case IlluminationModel::emissive:
      return "emissive";
    case IlluminationModel::ambient:
      return "ambient";
    case IlluminationModel::lambert:
      return "lambert";
    case IlluminationModel::blinn_phong:
      return "blinn-phong";
    case IlluminationModel::phong:
      return "phong";
  }
  return "blinn-phong";
}

std::optional<IlluminationModel> illumination_model_from_string(std::string_view name) noexcept {
  for (auto m : {IlluminationModel::emissive, IlluminationModel::ambient, IlluminationModel::lambert,
                 IlluminationModel::blinn_phong, IlluminationModel::phong})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

namespace {
Vec3 clamp01(Vec3 c) noexcept { return glm::clamp(c, Vec3(0.0f), Vec3(1.0f)); }
float clamp01(float c) noexcept { return std::fmin(std::fmax(c, 0.0f), 1.0f); }
}  // namespace

Color LitColor::combined() const noexcept { return {clamp01(Vec3(primary) + secondary), primary.a}; }

float gl_pow(float x, float y) noexcept {
  if (y == 0.0f) return 1.0f;  // (x)^0 = 1, as GL's LIT defines it
  if (x <= 0.0f) return 0.0f;
  return std::pow(x, y);
}

float attenuation(const Light& light, float distance) noexcept {
  if (light.position.w == 0.0f) return 1.0f;  // directional lights are not attenuated
  return 1.0f / (light.constant_attenuation + light.linear_attenuation * distance +
                 light.quadratic_attenuation * distance * distance);
}

float spot_factor(const Light& light, Vec3 to_light) noexcept {
  if (light.spot_cutoff == 180.0f || light.position.w == 0.0f) return 1.0f;
  const float cos_cutoff = std::cos(light.spot_cutoff * std::numbers::pi_v<float> / 180.0f);
  const float len = glm::length(light.spot_direction);
  if (!(len > 0.0f)) return 0.0f;
  const float cos_angle = glm::dot(-to_light, light.spot_direction / len);  // -L.S
  if (cos_angle < cos_cutoff) return 0.0f;
  return gl_pow(std::fmax(cos_angle, 0.0f), light.spot_exponent);
}

float lambert(Vec3 normal, Vec3 to_light) noexcept { return std::fmax(glm::dot(normal, to_light), 0.0f); }

float blinn_phong_specular(Vec3 normal, Vec3 to_light, Vec3 to_viewer, float shininess) noexcept {
  if (!(glm::dot(normal, to_light) > 0.0f)) return 0.0f;  // B
  const Vec3 sum = to_light + to_viewer;
  const float len = glm::length(sum);
  const float n_dot_h = len > 0.0f ? glm::dot(normal, sum / len) : 0.0f;
  return gl_pow(std::fmax(n_dot_h, 0.0f), shininess);
}

float phong_specular(Vec3 normal, Vec3 to_light, Vec3 to_viewer, float shininess) noexcept {
  const float n_dot_l = glm::dot(normal, to_light);
  if (!(n_dot_l > 0.0f)) return 0.0f;                         // B
  const Vec3 reflected = 2.0f * n_dot_l * normal - to_light;  // R = 2(N.L)N - L
  return gl_pow(std::fmax(glm::dot(reflected, to_viewer), 0.0f), shininess);
}

Vec3 to_viewer(Vec3 position, const LightModel& light_model) noexcept {
  if (!light_model.local_viewer) return {0.0f, 0.0f, 1.0f};
  const float len = glm::length(position);
  return len > 0.0f ? -position / len : Vec3(0.0f, 0.0f, 1.0f);
}

ShadeTerms shade_terms(IlluminationModel model, const Material& material, std::span<const Light> lights,
                       const LightModel& light_model, Vec3 position, Vec3 normal) noexcept {
  ShadeTerms t;
  t.alpha = material.diffuse.a;
  t.emission = Vec3(material.emission);  // I = k_e
  if (model == IlluminationModel::emissive) return t;

  const Vec3 ka(material.ambient), kd(material.diffuse), ks(material.specular);
  t.ambient = ka * Vec3(light_model.ambient);  // + k_a I_La
  const Vec3 viewer = to_viewer(position, light_model);

  for (const Light& light : lights) {
    if (!light.enabled) continue;
    Vec3 to_light;
    float distance = 0.0f;
    if (light.position.w == 0.0f) {
      const float len = glm::length(Vec3(light.position));
      to_light = len > 0.0f ? Vec3(light.position) / len : Vec3(0.0f, 0.0f, 1.0f);
    } else {
      const Vec3 vp = Vec3(light.position) / light.position.w - position;
      distance = glm::length(vp);
      to_light = distance > 0.0f ? vp / distance : Vec3(0.0f, 0.0f, 1.0f);
    }
    // att_j spot_j scales every term of light j, its ambient one included.
    const float scale = attenuation(light, distance) * spot_factor(light, to_light);
    if (scale == 0.0f) continue;
    t.ambient += scale * ka * Vec3(light.ambient);
    if (model == IlluminationModel::ambient) continue;
    t.diffuse += scale * lambert(normal, to_light) * kd * Vec3(light.diffuse);
    if (model == IlluminationModel::lambert) continue;
    const float fs = model == IlluminationModel::phong
                         ? phong_specular(normal, to_light, viewer, material.shininess)
                         : blinn_phong_specular(normal, to_light, viewer, material.shininess);
    t.specular += scale * fs * ks * Vec3(light.specular);
  }
  return t;
}

LitColor lit_color(const ShadeTerms& terms, const LightModel& light_model) noexcept {
  LitColor c;
  if (light_model.separate_specular) {
    c.primary = {clamp01(terms.emission + terms.ambient + terms.diffuse), clamp01(terms.alpha)};
    c.secondary = clamp01(terms.specular);
  } else {
    c.primary = {clamp01(terms.sum()), clamp01(terms.alpha)};
  }
  return c;
}

LitColor shade(IlluminationModel model, const Material& material, std::span<const Light> lights,
               const LightModel& light_model, Vec3 position, Vec3 normal) noexcept {
  return lit_color(shade_terms(model, material, lights, light_model, position, normal), light_model);
}

Vec3 brdf(IlluminationModel model, const Material& material, Vec3 normal, Vec3 w_in, Vec3 w_out) noexcept {
  if (model == IlluminationModel::emissive || model == IlluminationModel::ambient) return Vec3(0.0f);
  Vec3 f = lambert(normal, w_in) * Vec3(material.diffuse);
  if (model == IlluminationModel::lambert) return f;
  const float fs = model == IlluminationModel::phong ? phong_specular(normal, w_in, w_out, material.shininess)
                                                     : blinn_phong_specular(normal, w_in, w_out, material.shininess);
  return f + fs * Vec3(material.specular);
}

}  // namespace glint
