// glint's command line: parse flags, call the library, print.
#include "glint/presets.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>

namespace {

struct Flags {
  std::string input;
  std::string output;
  std::optional<int> width, height, threads;
  std::optional<std::string> model, shading;
  std::string max_memory = "4GiB";
  int frames = 10;
};

[[noreturn]] void input_error(const std::string& message) {
  std::cerr << "glint: error: " << message << '\n';
  std::exit(2);
}

std::size_t parse_bytes(const std::string& text) {
  std::size_t pos = 0;
  double value = 0;
  try {
    value = std::stod(text, &pos);
  } catch (...) {
    input_error("--max-memory: '" + text + "' is not a size (e.g. 512MiB, 4GiB)");
  }
  std::string unit = text.substr(pos);
  double scale = 1;
  if (unit.empty() || unit == "B")
    scale = 1;
  else if (unit == "K" || unit == "KiB" || unit == "k")
    scale = 1024.0;
  else if (unit == "M" || unit == "MiB")
    scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "GiB")
    scale = 1024.0 * 1024 * 1024;
  else
    input_error("--max-memory: unknown unit '" + unit + "' (use B, KiB, MiB or GiB)");
  if (!(value > 0) || value * scale > 1e18) input_error("--max-memory: must be a positive size");
  return static_cast<std::size_t>(value * scale);
}

bool is_obj(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj";
}

// Set by SIGINT / SIGTERM: the render stops and nothing is written.
std::atomic<bool> interrupted{false};
extern "C" void on_signal(int) { interrupted.store(true); }

// The scene an input names: none (the default scene), a scene file or a bare OBJ.
glint::Scene load_input(const std::string& input, glint::Warnings& warnings, std::size_t max_bytes) {
  if (input.empty()) return glint::default_scene();
  if (is_obj(input))
    return glint::scene_for_model(std::make_shared<const glint::Mesh>(glint::load_obj(input, &warnings, max_bytes)));
  return glint::load_scene(input, &warnings, max_bytes);
}

glint::RenderOptions render_options(const Flags& f) {
  glint::RenderOptions o;
  o.width = f.width;
  o.height = f.height;
  if (f.model) {
    o.model = glint::illumination_model_from_string(*f.model);
    if (!o.model)
      input_error("--model: unknown model '" + *f.model + "' (emissive, ambient, lambert, blinn-phong, phong)");
  }
  if (f.shading) {
    o.shading = glint::shading_from_string(*f.shading);
    if (!o.shading) input_error("--shading: unknown shading '" + *f.shading + "' (flat, gouraud, phong, normals)");
  }
  o.max_memory = parse_bytes(f.max_memory);
  o.threads = f.threads.value_or(0);
  o.cancel = &interrupted;
  return o;
}

void check_output(const std::string& output) {
  const std::filesystem::path path(output);
  if (!glint::is_image_path(path)) input_error(output + ": unknown image format (use .png or .ppm)");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) input_error(output + ": directory does not exist");
  if (access(dir.c_str(), W_OK) != 0) input_error(output + ": directory is not writable");
  if (std::filesystem::is_directory(path, ec)) input_error(output + ": is a directory");
}

void print_warnings(const glint::Warnings& warnings) {
  for (const auto& w : warnings) std::cerr << "glint: warning: " << w << '\n';
}

int run_render(const Flags& f) {
  const std::string output = f.output.empty() ? "default.png" : f.output;
  check_output(output);
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input(f.input, warnings, options.max_memory);
  print_warnings(warnings);
  const glint::Image image = glint::render(scene, options);
  if (interrupted) throw glint::Cancelled();
  glint::write_image(image, output);
  if (f.input.empty()) std::cout << "wrote " << output << " (the default scene)\n";
  return 0;
}

int run_bench(const Flags& f) {
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input(f.input, warnings, options.max_memory);
  print_warnings(warnings);
  glint::Renderer renderer;                              // keeps its buffers from frame to frame
  glint::Image image = renderer.render(scene, options);  // warm-up
  glint::RenderTimings sum;
  double encode = 0;
  // Each frame is rendered, then encoded as PNG as a render to a file would
  // be; ms_per_frame is the render alone, encode_ms is reported beside it.
  const auto scratch = std::filesystem::temp_directory_path() / ("glint-bench-" + std::to_string(getpid()) + ".png");
  double total = 0;
  for (int i = 0; i < f.frames; ++i) {
    glint::RenderTimings t;
    const auto r0 = std::chrono::steady_clock::now();
    renderer.render(scene, options, image, &t);
    const auto e0 = std::chrono::steady_clock::now();
    glint::write_image(image, scratch);
    encode += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - e0).count();
    total += std::chrono::duration<double, std::milli>(e0 - r0).count();
    sum.geometry += t.geometry, sum.binning += t.binning, sum.raster += t.raster, sum.shading += t.shading;
  }
  std::filesystem::remove(scratch);
  const double n = f.frames;
  std::printf(
      "frames: %d\ngeometry_ms: %.3f\nbinning_ms: %.3f\nraster_ms: %.3f\nshading_ms: %.3f\nencode_ms: %.3f\n"
      "ms_per_frame: %.3f\n",
      f.frames, sum.geometry / n, sum.binning / n, sum.raster / n, sum.shading / n, encode / n, total / n);
  return 0;
}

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

void add_render_flags(CLI::App* app, Flags& f) {
  app->add_option("--width", f.width, "image width in pixels (overrides the scene)")->check(CLI::Range(1, 1 << 20));
  app->add_option("--height", f.height, "image height in pixels (overrides the scene)")->check(CLI::Range(1, 1 << 20));
  app->add_option("--model", f.model, "illumination model: emissive, ambient, lambert, blinn-phong, phong");
  app->add_option("--shading", f.shading, "shading: flat, gouraud, phong, or normals (N as RGB)");
  app->add_option("--threads", f.threads, "worker threads (default: one per core)")->check(CLI::Range(1, 1024));
  app->add_option("--max-memory", f.max_memory,
                  "memory allowed for the image and for each mesh, e.g. 512MiB (default 4GiB)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "glint: Phong and Blinn-Phong local illumination, rendered as OpenGL does.\n"
      "With no command, renders the built-in default scene to default.png."};
  app.require_subcommand(0, 1);
  Flags f;
  CLI::App* render = app.add_subcommand("render", "render a scene file or a bare OBJ model to PNG or PPM");
  render->add_option("input", f.input, "scene file (.json) or model (.obj); none: the default scene");
  render->add_option("-o,--output", f.output, "output image, .png or .ppm (default: default.png)");
  add_render_flags(render, f);
  CLI::App* materials = app.add_subcommand("materials", "list the material presets (\"material\": \"preset:NAME\")");
  CLI::App* bench = app.add_subcommand("bench", "time N frames after one warm-up; last line ms_per_frame: X");
  bench->add_option("input", f.input, "scene file (.json) or model (.obj); none: the default scene");
  bench->add_option("--frames", f.frames, "frames to time (default 10)")->check(CLI::Range(1, 100000));
  add_render_flags(bench, f);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    if (const auto nl = message.find('\n'); nl != std::string::npos) message.resize(nl);
    input_error(message);
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (bench->parsed()) return run_bench(f);
    if (materials->parsed()) return run_materials();
    return run_render(f);
  } catch (const glint::Cancelled&) {
    std::cerr << "glint: interrupted; nothing written\n";
    return 130;
  } catch (const glint::InputError& e) {
    std::string where = e.file().empty() ? (f.input.empty() ? std::string() : f.input) : std::string();
    std::cerr << "glint: error: " << (where.empty() ? "" : where + ": ") << e.describe() << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "glint: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "glint: error: " << e.what() << '\n';
    return 1;
  }
}
