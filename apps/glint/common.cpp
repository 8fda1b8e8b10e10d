// What the commands share: flags to options, inputs, outputs, errors.
#include "cli.hpp"

#include "glint/batch.hpp"
#include "glint/mesh.hpp"
#include "glint/models.hpp"
#include "glint/threads.hpp"

#include "platform/platform.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

namespace glint::cli {

[[noreturn]] void input_error(const std::string& message) {
  std::cerr << "glint: error: " << message << '\n';
  std::exit(2);
}

bool is_obj(const std::string& path) { return glint::batch::is_model(path); }

std::atomic<bool> interrupted{false};
extern "C" void on_signal(int) { interrupted.store(true); }

std::vector<glint::SceneOverride> overrides(const Flags& f) {
  std::vector<glint::SceneOverride> out;
  for (const std::string& d : f.defines) {
    try {
      out.push_back(glint::parse_override(d));
    } catch (const glint::InputError& e) {
      input_error(std::string("-D: ") + e.what());
    }
  }
  return out;
}

namespace {

// The scene an input names; -D overrides need a scene file.
glint::Scene load_input(const Flags& f, glint::Warnings& warnings, std::size_t max_bytes) {
  if (!f.defines.empty() && (f.input.empty() || is_obj(f.input)))
    input_error("-D " + f.defines[0] + ": overrides need a scene file (.json); " +
                (f.input.empty() ? std::string("the default scene has none") : f.input + " is a model"));
  const bool model = !f.input.empty() && is_obj(f.input);
  for (const auto& [flag, given] : {std::pair{"--up", f.up.has_value()}, std::pair{"--view", f.view.has_value()},
                                    std::pair{"--crease", f.crease.has_value()}})
    if (given && !model)
      input_error(std::string(flag) + " frames a bare model (a model file: .obj, .stl, .ply, .gltf, ...); " +
                  (f.input.empty() ? std::string("the default scene") : f.input) + " is a scene with its own camera");
  if (f.input.empty()) return glint::default_scene();
  if (model) {
    glint::Framing framing;
    if (f.up) {
      const auto axis = glint::axis_from_string(*f.up);
      if (!axis) input_error("--up: '" + *f.up + "' is not an axis (+X, -X, +Y, -Y, +Z, -Z)");
      framing.up = *axis;
    }
    if (f.view) {
      const auto view = glint::view_from_string(*f.view);
      if (!view) input_error("--view: unknown view '" + *f.view + "' (iso, front, back, left, right, top, bottom)");
      framing.view = *view;
    }
    // One side alone keeps the framed scene's 16:9 (glint::render_size).
    if (f.width && f.height) framing.aspect = static_cast<float>(*f.width) / static_cast<float>(*f.height);
    glint::NormalOptions normals;
    normals.crease_angle = f.crease.value_or(glint::model_crease_angle);
    return glint::scene_for_model(
        std::make_shared<const glint::Mesh>(glint::load_model(f.input, &warnings, max_bytes, normals)), framing);
  }
  const auto o = overrides(f);
  glint::MeshCache cache = glint::model_mesh_cache();  // a scene's meshes in any format glint reads
  return glint::load_scene(f.input, o, &warnings, max_bytes, &cache);
}

}  // namespace

glint::Scene load_input_on_threads(const Flags& f, glint::Warnings& warnings, std::size_t max_bytes) {
  glint::Scene scene;
  glint::run_on_threads(f.threads.value_or(0), [&] { scene = load_input(f, warnings, max_bytes); });
  return scene;
}

glint::RenderOptions render_options(const Flags& f) {
  glint::RenderOptions o;
  o.width = f.width;
  o.height = f.height;
  o.scale = f.scale.value_or(1.0f);
  glint::batch::ItemOptions names;
  names.samples = f.samples, names.model = f.model, names.shading = f.shading, names.color = f.color;
  try {
    glint::batch::set_render_options(names, "--", o);
  } catch (const glint::InputError& e) {
    input_error(e.describe());
  }
  o.srgb = f.srgb;
  const auto bytes = glint::batch::parse_size(f.max_memory);
  if (!bytes)
    input_error("--max-memory: '" + f.max_memory + "' is not a size (such as 512MiB or 4GiB; B, KiB, MiB, GiB)");
  o.max_memory = *bytes;
  o.threads = f.threads.value_or(0);
  o.cancel = &interrupted;
  return o;
}

void check_directory(const std::string& output) {
  const std::filesystem::path path(output);
  std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  // Folders that are missing are made when the output is written
  // (make_parent); the nearest one that exists must be a writable folder.
  while (!std::filesystem::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
  if (!std::filesystem::exists(dir, ec)) dir = ".";
  if (!std::filesystem::is_directory(dir, ec)) input_error(output + ": " + dir.string() + " is not a directory");
  if (!glint::platform::writable_directory(dir)) input_error(output + ": directory " + dir.string() + " is not writable");
  if (std::filesystem::is_directory(path, ec)) input_error(output + ": is a directory");
}

void make_parent(const std::string& output) {
  const std::filesystem::path path(output);
  if (!path.has_parent_path()) return;
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) input_error(output + ": cannot make the directory " + path.parent_path().string() + ": " + ec.message());
}

void check_output(const std::string& output) {
  if (output == "-") input_error("-o -: only glint render writes to standard output");
  if (!glint::is_image_path(output)) input_error(output + ": unknown image format (use .png or .ppm)");
  check_directory(output);
}

void print_warnings(const glint::Warnings& warnings) {
  for (const auto& w : warnings) std::cerr << "glint: warning: " << w << '\n';
}

// A comma-separated list of numbers in [lo, hi).
std::vector<float> number_list(const std::string& flag, const std::string& text, double lo, double hi) {
  std::vector<float> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v))
      input_error(flag + ": '" + item + "' is not a number");
    if (v < lo || v >= hi)
      input_error(flag + ": " + item + " is out of range [" + std::to_string(lo).substr(0, 4) + ", " +
                  (hi > 1e30 ? std::string("inf") : std::to_string(hi).substr(0, 4)) + ")");
    out.push_back(static_cast<float>(v));
    start = comma + 1;
  }
  return out;
}

}  // namespace glint::cli
