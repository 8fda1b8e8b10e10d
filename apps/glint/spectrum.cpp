// glint spectrum: the wavelength slide for one object of a scene.
#include "cli.hpp"

#include "glint/teach/spectrum_plot.hpp"

#include <cstdio>
#include <filesystem>

namespace glint::cli {

int run_spectrum(const Flags& f) {
  const std::string ext = std::filesystem::path(f.output).extension().string();
  if (ext != ".svg" && ext != ".png") input_error(f.output + ": unknown plot format (use .svg or .png)");
  check_directory(f.output);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, render_options(f).max_memory);
  print_warnings(warnings);
  if (f.object < 0 || static_cast<std::size_t>(f.object) >= scene.objects.size())
    input_error("--object " + std::to_string(f.object) + ": the scene has " + std::to_string(scene.objects.size()) +
                " objects (0 to " + std::to_string(static_cast<long>(scene.objects.size()) - 1) + ")");
  const glint::SpectrumCurves c = glint::spectrum_curves(scene, static_cast<std::size_t>(f.object));
  make_parent(f.output);
  glint::write_spectrum_plot(c, f.output, f.width.value_or(900), f.height.value_or(520));
  std::printf("diffuse at N.L = 1, per wavelength: (%.4f, %.4f, %.4f); per RGB channel: (%.4f, %.4f, %.4f)\n",
              double(c.spectral.r), double(c.spectral.g), double(c.spectral.b), double(c.rgb.r), double(c.rgb.g),
              double(c.rgb.b));
  std::printf("wrote %s\n", f.output.c_str());
  return 0;
}

}  // namespace glint::cli
