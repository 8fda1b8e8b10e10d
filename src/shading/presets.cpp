// The classic OpenGL material table. The numbers are those of F. Devernay's
// "OpenGL/VRML Materials" table (after the SGI material set), whose
// shininess is given as a fraction of 128; here it is n_s itself (x 128).
// The polished metals and pewter come from the same SGI set.
#include "glint/presets.hpp"

#include <array>

namespace glint {
namespace {

Material make(Vec3 ka, Vec3 kd, Vec3 ks, float shininess_fraction) {
  return {
      .ambient = {ka, 1.0f}, .diffuse = {kd, 1.0f}, .specular = {ks, 1.0f}, .shininess = shininess_fraction * 128.0f};
}

const std::array presets = {
    MaterialPreset{"brass", "classic table",
                   make({0.329412f, 0.223529f, 0.027451f}, {0.780392f, 0.568627f, 0.113725f},
                        {0.992157f, 0.941176f, 0.807843f}, 0.21794872f)},
    MaterialPreset{
        "bronze", "classic table",
        make({0.2125f, 0.1275f, 0.054f}, {0.714f, 0.4284f, 0.18144f}, {0.393548f, 0.271906f, 0.166721f}, 0.2f)},
    MaterialPreset{"polished-bronze", "classic table",
                   make({0.25f, 0.148f, 0.06475f}, {0.4f, 0.2368f, 0.1036f}, {0.774597f, 0.458561f, 0.200621f}, 0.6f)},
    MaterialPreset{"chrome", "classic table",
                   make({0.25f, 0.25f, 0.25f}, {0.4f, 0.4f, 0.4f}, {0.774597f, 0.774597f, 0.774597f}, 0.6f)},
    MaterialPreset{
        "copper", "classic table",
        make({0.19125f, 0.0735f, 0.0225f}, {0.7038f, 0.27048f, 0.0828f}, {0.256777f, 0.137622f, 0.086014f}, 0.1f)},
    MaterialPreset{
        "polished-copper", "classic table",
        make({0.2295f, 0.08825f, 0.0275f}, {0.5508f, 0.2118f, 0.066f}, {0.580594f, 0.223257f, 0.0695701f}, 0.4f)},
    MaterialPreset{
        "gold", "classic table",
        make({0.24725f, 0.1995f, 0.0745f}, {0.75164f, 0.60648f, 0.22648f}, {0.628281f, 0.555802f, 0.366065f}, 0.4f)},
    MaterialPreset{
        "polished-gold", "classic table",
        make({0.24725f, 0.2245f, 0.0645f}, {0.34615f, 0.3143f, 0.0903f}, {0.797357f, 0.723991f, 0.208006f}, 0.65f)},
    MaterialPreset{
        "silver", "classic table",
        make({0.19225f, 0.19225f, 0.19225f}, {0.50754f, 0.50754f, 0.50754f}, {0.508273f, 0.508273f, 0.508273f}, 0.4f)},
    MaterialPreset{
        "polished-silver", "classic table",
        make({0.23125f, 0.23125f, 0.23125f}, {0.2775f, 0.2775f, 0.2775f}, {0.773911f, 0.773911f, 0.773911f}, 0.7f)},
    MaterialPreset{"pewter", "classic table",
                   make({0.105882f, 0.058824f, 0.113725f}, {0.427451f, 0.470588f, 0.541176f},
                        {0.333333f, 0.333333f, 0.521569f}, 0.076923f)},
    MaterialPreset{
        "emerald", "classic table",
        make({0.0215f, 0.1745f, 0.0215f}, {0.07568f, 0.61424f, 0.07568f}, {0.633f, 0.727811f, 0.633f}, 0.6f)},
    MaterialPreset{"jade", "classic table",
                   make({0.135f, 0.2225f, 0.1575f}, {0.54f, 0.89f, 0.63f}, {0.316228f, 0.316228f, 0.316228f}, 0.1f)},
    MaterialPreset{
        "obsidian", "classic table",
        make({0.05375f, 0.05f, 0.06625f}, {0.18275f, 0.17f, 0.22525f}, {0.332741f, 0.328634f, 0.346435f}, 0.3f)},
    MaterialPreset{
        "pearl", "classic table",
        make({0.25f, 0.20725f, 0.20725f}, {1.0f, 0.829f, 0.829f}, {0.296648f, 0.296648f, 0.296648f}, 0.088f)},
    MaterialPreset{
        "ruby", "classic table",
        make({0.1745f, 0.01175f, 0.01175f}, {0.61424f, 0.04136f, 0.04136f}, {0.727811f, 0.626959f, 0.626959f}, 0.6f)},
    MaterialPreset{
        "turquoise", "classic table",
        make({0.1f, 0.18725f, 0.1745f}, {0.396f, 0.74151f, 0.69102f}, {0.297254f, 0.30829f, 0.306678f}, 0.1f)},
    MaterialPreset{"black-plastic", "classic table",
                   make({0.0f, 0.0f, 0.0f}, {0.01f, 0.01f, 0.01f}, {0.5f, 0.5f, 0.5f}, 0.25f)},
    MaterialPreset{
        "cyan-plastic", "classic table",
        make({0.0f, 0.1f, 0.06f}, {0.0f, 0.50980392f, 0.50980392f}, {0.50196078f, 0.50196078f, 0.50196078f}, 0.25f)},
    MaterialPreset{"green-plastic", "classic table",
                   make({0.0f, 0.0f, 0.0f}, {0.1f, 0.35f, 0.1f}, {0.45f, 0.55f, 0.45f}, 0.25f)},
    MaterialPreset{"red-plastic", "classic table",
                   make({0.0f, 0.0f, 0.0f}, {0.5f, 0.0f, 0.0f}, {0.7f, 0.6f, 0.6f}, 0.25f)},
    MaterialPreset{"white-plastic", "classic table",
                   make({0.0f, 0.0f, 0.0f}, {0.55f, 0.55f, 0.55f}, {0.7f, 0.7f, 0.7f}, 0.25f)},
    MaterialPreset{"yellow-plastic", "classic table",
                   make({0.0f, 0.0f, 0.0f}, {0.5f, 0.5f, 0.0f}, {0.6f, 0.6f, 0.5f}, 0.25f)},
    MaterialPreset{"black-rubber", "classic table",
                   make({0.02f, 0.02f, 0.02f}, {0.01f, 0.01f, 0.01f}, {0.4f, 0.4f, 0.4f}, 0.078125f)},
    MaterialPreset{"cyan-rubber", "classic table",
                   make({0.0f, 0.05f, 0.05f}, {0.4f, 0.5f, 0.5f}, {0.04f, 0.7f, 0.7f}, 0.078125f)},
    MaterialPreset{"green-rubber", "classic table",
                   make({0.0f, 0.05f, 0.0f}, {0.4f, 0.5f, 0.4f}, {0.04f, 0.7f, 0.04f}, 0.078125f)},
    MaterialPreset{"red-rubber", "classic table",
                   make({0.05f, 0.0f, 0.0f}, {0.5f, 0.4f, 0.4f}, {0.7f, 0.04f, 0.04f}, 0.078125f)},
    MaterialPreset{"white-rubber", "classic table",
                   make({0.05f, 0.05f, 0.05f}, {0.5f, 0.5f, 0.5f}, {0.7f, 0.7f, 0.7f}, 0.078125f)},
    MaterialPreset{"yellow-rubber", "classic table",
                   make({0.05f, 0.05f, 0.0f}, {0.5f, 0.5f, 0.4f}, {0.7f, 0.7f, 0.04f}, 0.078125f)},
    MaterialPreset{"metal", "lecture: large n_s, small k_d and large k_s in the metal's color (steel blue here)",
                   metal({0.55f, 0.6f, 0.7f})},
    MaterialPreset{"plastic", "lecture: medium n_s, medium k_d in the plastic's color, white k_s (orange here)",
                   plastic({0.9f, 0.45f, 0.1f})},
    MaterialPreset{"planet", "lecture: n_s 0 and k_s 0, diffuse only (a blue-green planet here)",
                   planet({0.25f, 0.55f, 0.6f})},
};

}  // namespace

Material metal(Vec3 color) noexcept {
  return {.ambient = {0.1f * color, 1.0f},
          .diffuse = {0.2f * color, 1.0f},
          .specular = {0.8f * color, 1.0f},
          .shininess = 80.0f};
}

Material plastic(Vec3 color) noexcept {
  return {.ambient = {0.1f * color, 1.0f},
          .diffuse = {0.6f * color, 1.0f},
          .specular = {0.3f, 0.3f, 0.3f, 1.0f},
          .shininess = 30.0f};
}

Material planet(Vec3 color) noexcept {
  return {.ambient = {0.1f * color, 1.0f},
          .diffuse = {0.85f * color, 1.0f},
          .specular = {0.0f, 0.0f, 0.0f, 1.0f},
          .shininess = 0.0f};
}

std::span<const MaterialPreset> material_presets() noexcept { return presets; }

std::optional<Material> find_material_preset(std::string_view name) noexcept {
  for (const MaterialPreset& p : presets)
    if (p.name == name) return p.material;
  return std::nullopt;
}

}  // namespace glint
