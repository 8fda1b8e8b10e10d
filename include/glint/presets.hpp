// Material presets: the classic table of OpenGL materials, and the lecture's
// guidance for metal, plastic and planet surfaces.
#pragma once

#include "glint/shading.hpp"

#include <optional>
#include <span>
#include <string_view>

namespace glint {

// A named material.
struct MaterialPreset {
  std::string_view name;         // as written after "preset:" in scene files, e.g. "polished-gold"
  std::string_view description;  // one line
  Material material;
};

// Every preset, in the order `glint materials` lists them.
std::span<const MaterialPreset> material_presets() noexcept;

// The preset of that name, if there is one.
std::optional<Material> find_material_preset(std::string_view name) noexcept;

// The lecture's guidance ("Choosing the parameters"), for any color:
// metal: large n_s, k_d small and k_s large, both in the metal's color.
Material metal(Vec3 color) noexcept;
// plastic: medium n_s, k_d medium in the plastic's color, k_s white.
Material plastic(Vec3 color) noexcept;
// planet: n_s 0, k_s 0, only diffuse (and a little ambient) in its color.
Material planet(Vec3 color) noexcept;

}  // namespace glint
