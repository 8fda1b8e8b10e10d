// glint thumbnail: a desktop thumbnailer (the freedesktop thumbnail
// specification): a model file to a square PNG with a transparent background.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/threads.hpp"

#include <memory>

namespace glint::cli {

int run_thumbnail(const Flags& f) {
  if (f.input.empty() || f.output.empty()) input_error("thumbnail: INPUT and OUTPUT are required");
  if (!is_obj(f.input)) input_error(f.input + ": not a model glint reads (.obj)");
  check_output(f.output);
  glint::RenderOptions options = render_options(f);
  options.width = options.height = f.size;
  glint::Warnings warnings;  // a file manager shows none of them
  glint::NormalOptions normals;
  normals.crease_angle = glint::model_crease_angle;
  glint::Framing framing;
  framing.aspect = 1.0f;
  glint::Scene scene;
  glint::run_on_threads(f.threads.value_or(0), [&] {
    scene = glint::scene_for_model(
        std::make_shared<const glint::Mesh>(glint::load_obj(f.input, &warnings, options.max_memory, normals)), framing);
  });
  scene.background.a = 0.0f;  // transparent where the model is not
  const glint::Image image = glint::render(scene, options);
  if (interrupted) throw glint::Cancelled();
  glint::write_image(image, f.output, options.threads);
  return 0;
}

}  // namespace glint::cli
