// glint render: a scene file, a bare OBJ or the default scene to PNG or PPM.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/teach/sheet.hpp"

#include <cstdio>
#include <iostream>

namespace glint::cli {

int run_render(const Flags& f) {
  const std::string output = f.output.empty() ? "default.png" : f.output;
  const bool to_stdout = output == "-";  // PNG on standard output, and nothing else there
  if (!to_stdout) check_output(output);
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, options.max_memory);
  print_warnings(warnings);
  const glint::Image image = glint::render(scene, options);
  if (interrupted) throw glint::Cancelled();
  if (to_stdout) {
    glint::write_image(f.caption.empty() ? image : glint::captioned(image, f.caption), stdout, "png", "standard output", options.threads);
    return 0;
  }
  make_parent(output);
  glint::write_image(f.caption.empty() ? image : glint::captioned(image, f.caption), output, options.threads);
  if (f.input.empty()) std::cout << "wrote " << output << " (the default scene)\n";
  return 0;
}

}  // namespace glint::cli
