// glint thumbnail: a desktop thumbnailer (the freedesktop thumbnail
// specification): a model file to a square PNG with a transparent background.
#include "cli.hpp"

#include "glint/image.hpp"
#include "glint/models.hpp"
#include "glint/threads.hpp"

#include <memory>

namespace glint::cli {

// A file manager waits for its thumbnails: a model assimp has not read in
// this long is given up (a 1M-triangle model takes well under a second).
constexpr double thumbnail_seconds = 10.0;

int run_thumbnail(const Flags& f) {
  if (f.input.empty() || f.output.empty()) input_error("thumbnail: INPUT and OUTPUT are required");
  if (!is_obj(f.input))
    input_error(f.input + ": not a model glint reads (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx)");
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
    scene = glint::scene_for_model(std::make_shared<const glint::Mesh>(glint::load_model(
                                       f.input, &warnings, options.max_memory, normals, thumbnail_seconds)),
                                   framing);
  });
  scene.background.a = 0.0f;  // transparent where the model is not
  const glint::Image image = glint::render(scene, options);
  if (interrupted) throw glint::Cancelled();
  make_parent(f.output);
  glint::write_image(image, f.output, options.threads);
  return 0;
}

}  // namespace glint::cli
