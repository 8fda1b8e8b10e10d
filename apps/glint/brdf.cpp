// glint brdf: BRDF lobes, plotted or rendered in 3D.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/teach/lobe.hpp"
#include "glint/teach/sheet.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace glint::cli {

int run_brdf(const Flags& f) {
  if (f.output.empty()) input_error("brdf: -o FILE is required (.svg or .png; .png or .ppm with --3d)");
  const std::string ext = std::filesystem::path(f.output).extension().string();
  if (f.three_d) {
    check_output(f.output);
  } else {
    if (ext != ".svg" && ext != ".png") input_error(f.output + ": unknown plot format (use .svg or .png)");
    check_directory(f.output);
  }
  std::vector<glint::IlluminationModel> models;
  for (std::size_t start = 0; start <= f.lobe_models.size();) {
    const std::size_t comma = std::min(f.lobe_models.find(',', start), f.lobe_models.size());
    const std::string name = f.lobe_models.substr(start, comma - start);
    const auto m = glint::illumination_model_from_string(name);
    if (!m || (*m != glint::IlluminationModel::phong && *m != glint::IlluminationModel::blinn_phong &&
               *m != glint::IlluminationModel::lambert))
      input_error("--model: '" + name + "' has no lobe to plot (use blinn-phong, phong or lambert)");
    models.push_back(*m);
    start = comma + 1;
  }
  const auto kd = number_list("--kd", f.kd, 0, 1e6), ks = number_list("--ks", f.ks, 0, 1e6),
             ns = number_list("--ns", f.ns, 0, 1e6), theta = number_list("--theta-in", f.theta_in, 0, 90);
  std::vector<glint::Lobe> lobes;
  for (auto m : models)
    for (float a : kd)
      for (float b : ks)
        for (float c : ns)
          for (float t : theta) lobes.push_back({m, a, b, c, t});
  if (lobes.size() > 16) input_error("brdf: " + std::to_string(lobes.size()) + " lobes; at most 16 in one plot");

  std::printf("%10s %10s %12s %10s  %s\n", "f_r at N", "mirror", "f_r mirror", "peak at", "lobe");
  for (const glint::Lobe& l : lobes) {
    const glint::LobePeak peak = glint::lobe_peak(l);
    char at[32];
    if (peak.flat) std::snprintf(at, sizeof at, "%10s", "flat");
    else std::snprintf(at, sizeof at, "%9.1f°", std::round(peak.theta_out * 10.0) / 10.0 + 0.0);  // never -0.0
    std::printf("%10.5f %9.1f° %12.5f %s  %s\n", glint::lobe_value(l, 0.0f), static_cast<double>(l.theta_in),
                glint::lobe_value(l, l.theta_in), at, glint::lobe_label(l).c_str());
  }
  if (!f.three_d) {
    make_parent(f.output);
    glint::write_lobe_plot(lobes, f.output, f.width.value_or(900), f.height.value_or(460));
  } else {
    glint::RenderOptions options = render_options(f);
    glint::Sheet sheet;
    sheet.title = "BRDF lobes in 3D: f_r(ω_in, ω_out) ω_out over the hemisphere (white rod N, gold rod ω_in)";
    sheet.columns = static_cast<int>(std::min<std::size_t>(lobes.size(), 4));
    for (const glint::Lobe& l : lobes) {
      const glint::Scene scene = glint::lobe_scene(l, f.width.value_or(480), f.height.value_or(360));
      sheet.cells.push_back({glint::render(scene, options), glint::lobe_label(l, lobes)});
      if (interrupted) throw glint::Cancelled();
    }
    make_parent(f.output);
    glint::write_image(glint::draw_sheet(sheet), f.output, f.threads.value_or(0));
  }
  std::printf("wrote %s\n", f.output.c_str());
  return 0;
}

}  // namespace glint::cli
