// glint compare: renders side by side with their amplified differences.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/teach/sweep.hpp"

#include <cstdio>

namespace glint::cli {

int run_compare(const Flags& f) {
  if (f.output.empty()) input_error("compare: -o FILE is required");
  check_output(f.output);
  glint::CompareBy by = glint::CompareBy::shading;
  if (f.by == "model")
    by = glint::CompareBy::model;
  else if (f.by == "color")
    by = glint::CompareBy::color;
  else if (f.by != "shading")
    input_error("--by: unknown '" + f.by + "' (use model, shading or color)");
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, options.max_memory);
  print_warnings(warnings);
  const glint::Comparison c = glint::compare(scene, by, options, f.amplify);
  if (interrupted) throw glint::Cancelled();
  for (const glint::Difference& d : c.differences)
    std::printf("%-26s largest difference %3d/255, %zu pixels differ, shown x%d\n", d.label.c_str(), d.max, d.pixels,
                d.amplify);
  make_parent(f.output);
  glint::write_image(glint::draw_sheet(c.sheet), f.output, f.threads.value_or(0));
  std::printf("wrote %s\n", f.output.c_str());
  return 0;
}

}  // namespace glint::cli
