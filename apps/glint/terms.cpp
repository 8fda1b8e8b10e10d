// glint terms: the render split by the terms of the lighting equation.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/teach/terms_sheet.hpp"

#include <cstdio>

namespace glint::cli {

namespace {

std::string describe_color(const float* c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", c[0], c[1], c[2]);
  return buf;
}

}  // namespace

int run_terms(const Flags& f) {
  if (f.output.empty()) input_error("terms: -o PREFIX is required (writes PREFIX-diffuse.png, ...)");
  check_directory(f.output + "-sheet.png");
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, options.max_memory);
  print_warnings(warnings);
  if (options.shading.value_or(scene.shading) == glint::Shading::normals)
    input_error("terms: the normals view has no lighting terms (use flat, gouraud or phong)");
  options.max_memory /= 16;  // five terms, floats and bytes, and the sum
  const glint::TermRenders t = glint::render_terms(scene, options);
  if (interrupted) throw glint::Cancelled();

  const glint::TermsSheet sheet = glint::terms_sheet(t, f.boost);  // --boost brightens faint terms in the sheet
  make_parent(f.output + "-sheet.png");
  std::printf("%-16s %-32s %s\n", "term", "largest r g b (unclamped)", "file");
  for (std::size_t k = 0; k < glint::all_terms.size(); ++k) {
    const std::string name(glint::to_string(glint::all_terms[k]));
    const std::string file = f.output + "-" + name + ".png";
    glint::write_image(t.images[k], file, f.threads.value_or(0));  // the files are as drawn
    if (f.floats) glint::write_pfm(t.terms[k], f.output + "-" + name + ".pfm");
    std::printf("%-16s %-32s %s\n", name.c_str(), describe_color(sheet.largest[k].data()).c_str(), file.c_str());
  }
  glint::write_image(sheet.sum, f.output + "-sum.png", f.threads.value_or(0));
  if (f.floats) glint::write_pfm(t.sum, f.output + "-sum.pfm");
  glint::write_image(glint::draw_sheet(sheet.sheet), f.output + "-sheet.png", f.threads.value_or(0));
  const std::size_t clamped = sheet.clamped;
  std::printf("%-16s %-32s %s\n", "sum", "", (f.output + "-sum.png").c_str());
  std::printf("pixels where the rounded sum differs from the render: %zu%s\n", clamped,
              clamped == 0 ? ""
              : options.shading.value_or(scene.shading) == glint::Shading::gouraud
                  ? " (gouraud clamps each vertex's color before interpolating)"
                  : " (separate specular clamps the primary and secondary colors apart)");
  std::printf("wrote %s-sheet.png\n", f.output.c_str());
  return 0;
}

}  // namespace glint::cli
