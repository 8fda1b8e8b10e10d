// glint sweep: a contact sheet of renders with scene keys varied.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/teach/sweep.hpp"

#include "platform/platform.hpp"

#include <cstdio>

namespace glint::cli {

int run_sweep(const Flags& f) {
  if (f.input.empty() || is_obj(f.input)) input_error("sweep: needs a scene file (.json) whose keys it varies");
  if (f.varies.empty()) input_error("sweep: give at least one --vary PATH=v1,v2,...");
  if (f.output.empty()) input_error("sweep: -o FILE is required");
  check_output(f.output);
  glint::RenderOptions options = render_options(f);
  std::vector<glint::Vary> varies;
  for (const std::string& v : f.varies) try {
      varies.push_back(glint::parse_vary(v));
    } catch (const glint::InputError& e) {
      input_error(e.what());
    }
  const auto fixed = overrides(f);
  const std::string text = glint::read_scene_text(f.input);
  const bool tty = glint::platform::is_terminal(stderr);
  glint::Warnings warnings;
  const glint::SweepResult result = glint::sweep(
      text, f.input, varies, fixed, options,
      [&](int done, int total) {
        if (tty) std::fprintf(stderr, "\rsweep: %d/%d cells%s", done, total, done == total ? "\n" : "");
      },
      &warnings);
  print_warnings(warnings);
  if (interrupted) throw glint::Cancelled();
  glint::Sheet sheet = result.sheet;
  sheet.caption = f.caption;
  make_parent(f.output);
  glint::write_image(glint::draw_sheet(sheet), f.output, f.threads.value_or(0));
  std::printf("wrote %s (%d x %d cells)\n", f.output.c_str(), result.columns, result.rows);
  return 0;
}

}  // namespace glint::cli
