// glint materials: the material presets.
#include "cli.hpp"

#include "glint/presets.hpp"

#include <cstdio>

namespace glint::cli {

int run_materials() {
  std::printf("%-16s %-26s %-26s %-26s %8s  %s\n", "preset:NAME", "ambient k_a", "diffuse k_d", "specular k_s", "n_s",
              "");
  auto rgb = [](const glint::Color& c) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f", c.r, c.g, c.b);
    return std::string(buf);
  };
  for (const glint::MaterialPreset& p : glint::material_presets())
    std::printf("%-16.*s %-26s %-26s %-26s %8.3f  %.*s\n", int(p.name.size()), p.name.data(),
                rgb(p.material.ambient).c_str(), rgb(p.material.diffuse).c_str(), rgb(p.material.specular).c_str(),
                p.material.shininess, int(p.description.size()), p.description.data());
  return 0;
}

}  // namespace glint::cli
