// glint's command line: parse flags, call the library, print.
#include "glint/presets.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/teach/lobe.hpp"
#include "glint/teach/sheet.hpp"
#include "glint/teach/sweep.hpp"
#include "glint/terms.hpp"
#include "glint/threads.hpp"
#include "glint/version.hpp"

#include "platform/platform.hpp"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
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
  std::vector<std::string> defines;  // -D PATH=VALUE
  bool floats = false;               // terms --float
  bool boost = false;                // terms --boost
  std::vector<std::string> varies;   // sweep --vary
  std::string by = "shading";        // compare --by
  int amplify = 0;                   // compare --amplify
  // brdf
  std::string lobe_models = "blinn-phong", kd = "0.5", ks = "0.5", ns = "1,10,100", theta_in = "45";
  bool three_d = false;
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

// The scene an input names: none (the default scene), a scene file or a bare
// OBJ; -D overrides need a scene file.
glint::Scene load_input(const Flags& f, glint::Warnings& warnings, std::size_t max_bytes) {
  if (!f.defines.empty() && (f.input.empty() || is_obj(f.input)))
    input_error("-D " + f.defines[0] + ": overrides need a scene file (.json); " +
                (f.input.empty() ? std::string("the default scene has none") : f.input + " is a model"));
  if (f.input.empty()) return glint::default_scene();
  if (is_obj(f.input))
    return glint::scene_for_model(std::make_shared<const glint::Mesh>(glint::load_obj(f.input, &warnings, max_bytes)));
  const auto o = overrides(f);
  return glint::load_scene(f.input, o, &warnings, max_bytes);
}

// The same on --threads threads (meshes are parsed in parallel).
glint::Scene load_input_on_threads(const Flags& f, glint::Warnings& warnings, std::size_t max_bytes) {
  glint::Scene scene;
  glint::run_on_threads(f.threads.value_or(0), [&] { scene = load_input(f, warnings, max_bytes); });
  return scene;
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

void check_directory(const std::string& output) {
  const std::filesystem::path path(output);
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) input_error(output + ": directory does not exist");
  if (access(dir.c_str(), W_OK) != 0) input_error(output + ": directory is not writable");
  if (std::filesystem::is_directory(path, ec)) input_error(output + ": is a directory");
}

void check_output(const std::string& output) {
  if (!glint::is_image_path(output)) input_error(output + ": unknown image format (use .png or .ppm)");
  check_directory(output);
}

void print_warnings(const glint::Warnings& warnings) {
  for (const auto& w : warnings) std::cerr << "glint: warning: " << w << '\n';
}

int run_render(const Flags& f) {
  const std::string output = f.output.empty() ? "default.png" : f.output;
  check_output(output);
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, options.max_memory);
  print_warnings(warnings);
  const glint::Image image = glint::render(scene, options);
  if (interrupted) throw glint::Cancelled();
  glint::write_image(image, output, options.threads);
  if (f.input.empty()) std::cout << "wrote " << output << " (the default scene)\n";
  return 0;
}

int run_bench(const Flags& f) {
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, options.max_memory);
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
    glint::write_image(image, scratch, options.threads);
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

std::string describe_color(const float* c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", c[0], c[1], c[2]);
  return buf;
}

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

  static const char* const formulas[] = {"k_e", "k_a I_La", "sum_j k_a I_La,j", "sum_j k_d I_Ld,j (N.L)",
                                         "sum_j k_s I_Ls,j f_s"};
  glint::Sheet sheet;
  sheet.columns = 3;
  sheet.title = "the lighting equation term by term";
  std::printf("%-16s %-32s %s\n", "term", "largest r g b (unclamped)", "file");
  for (std::size_t k = 0; k < glint::all_terms.size(); ++k) {
    const std::string name(glint::to_string(glint::all_terms[k]));
    const std::string file = f.output + "-" + name + ".png";
    glint::write_image(t.images[k], file, f.threads.value_or(0));
    if (f.floats) glint::write_pfm(t.terms[k], f.output + "-" + name + ".pfm");
    float top[3] = {0, 0, 0};
    for (std::size_t i = 0; i < t.terms[k].rgb.size(); ++i) top[i % 3] = std::max(top[i % 3], t.terms[k].rgb[i]);
    std::printf("%-16s %-32s %s\n", name.c_str(), describe_color(top).c_str(), file.c_str());
    // --boost brightens faint terms in the sheet (the files are as drawn):
    // times the largest power of two, up to 64, that keeps them below 1.
    const float largest = std::max({top[0], top[1], top[2]});
    int boost = 1;
    while (f.boost && boost < 64 && largest > 0.0f && largest * static_cast<float>(2 * boost) <= 1.0f) boost *= 2;
    if (boost == 1) {
      sheet.cells.push_back({t.images[k], name + "\n" + formulas[k]});
    } else {
      glint::FloatImage brighter = t.terms[k];
      for (float& v : brighter.rgb) v *= static_cast<float>(boost);
      sheet.cells.push_back({glint::to_bytes(brighter), name + " ×" + std::to_string(boost) + "\n" + formulas[k]});
    }
  }
  const glint::Image sum = glint::to_bytes(t.sum);
  glint::write_image(sum, f.output + "-sum.png", f.threads.value_or(0));
  if (f.floats) glint::write_pfm(t.sum, f.output + "-sum.pfm");
  std::size_t clamped = 0;
  for (std::size_t i = 0; i < sum.rgb.size(); i += 3)
    clamped += sum.rgb[i] != t.render.rgb[i] || sum.rgb[i + 1] != t.render.rgb[i + 1] ||
               sum.rgb[i + 2] != t.render.rgb[i + 2];
  sheet.cells.push_back({sum, "sum\n= the render"});
  glint::write_image(glint::draw_sheet(sheet), f.output + "-sheet.png", f.threads.value_or(0));
  std::printf("%-16s %-32s %s\n", "sum", "", (f.output + "-sum.png").c_str());
  std::printf("pixels where the rounded sum differs from the render: %zu%s\n", clamped,
              clamped == 0 ? ""
              : options.shading.value_or(scene.shading) == glint::Shading::gouraud
                  ? " (gouraud clamps each vertex's color before interpolating)"
                  : " (separate specular clamps the primary and secondary colors apart)");
  std::printf("wrote %s-sheet.png\n", f.output.c_str());
  return 0;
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
    float peak = -1, at = 0;
    for (int k = 0; k <= 7200; ++k) {
      const float theta_out = -90.0f + 180.0f * static_cast<float>(k) / 7200.0f;
      if (const float v = glint::lobe_value(l, theta_out); v > peak) peak = v, at = theta_out;
    }
    std::printf("%10.5f %9.1f° %12.5f %9.1f°  %s\n", glint::lobe_value(l, 0.0f), l.theta_in,
                glint::lobe_value(l, l.theta_in), at, glint::lobe_label(l).c_str());
  }
  if (!f.three_d) {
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
    glint::write_image(glint::draw_sheet(sheet), f.output, f.threads.value_or(0));
  }
  std::printf("wrote %s\n", f.output.c_str());
  return 0;
}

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
  glint::write_image(glint::draw_sheet(result.sheet), f.output, f.threads.value_or(0));
  std::printf("wrote %s (%d x %d cells)\n", f.output.c_str(), result.columns, result.rows);
  return 0;
}

int run_compare(const Flags& f) {
  if (f.output.empty()) input_error("compare: -o FILE is required");
  check_output(f.output);
  glint::CompareBy by = glint::CompareBy::shading;
  if (f.by == "model")
    by = glint::CompareBy::model;
  else if (f.by != "shading")
    input_error("--by: unknown '" + f.by + "' (use model or shading)");
  glint::RenderOptions options = render_options(f);
  glint::Warnings warnings;
  const glint::Scene scene = load_input_on_threads(f, warnings, options.max_memory);
  print_warnings(warnings);
  const glint::Comparison c = glint::compare(scene, by, options, f.amplify);
  if (interrupted) throw glint::Cancelled();
  for (const glint::Difference& d : c.differences)
    std::printf("%-26s largest difference %3d/255, %zu pixels differ, shown x%d\n", d.label.c_str(), d.max, d.pixels,
                d.amplify);
  glint::write_image(glint::draw_sheet(c.sheet), f.output, f.threads.value_or(0));
  std::printf("wrote %s\n", f.output.c_str());
  return 0;
}

void add_define_flag(CLI::App* app, Flags& f) {
  app->add_option("-D,--define", f.defines, "set a scene key by its JSON path: -D objects[0].material.shininess=40")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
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
  app.set_version_flag("--version", std::string("glint ") + glint::version());
  Flags f;
  CLI::App* render = app.add_subcommand("render", "render a scene file or a bare OBJ model to PNG or PPM");
  render->add_option("input", f.input, "scene file (.json) or model (.obj); none: the default scene");
  render->add_option("-o,--output", f.output, "output image, .png or .ppm (default: default.png)");
  add_render_flags(render, f);
  add_define_flag(render, f);
  CLI::App* materials = app.add_subcommand("materials", "list the material presets (\"material\": \"preset:NAME\")");
  CLI::App* bench = app.add_subcommand("bench", "time N frames after one warm-up; last line ms_per_frame: X");
  bench->add_option("input", f.input, "scene file (.json) or model (.obj); none: the default scene");
  bench->add_option("--frames", f.frames, "frames to time (default 10)")->check(CLI::Range(1, 100000));
  add_render_flags(bench, f);
  add_define_flag(bench, f);

  CLI::App* terms = app.add_subcommand("terms", "write the render split by term: emission, ambient, diffuse, specular");
  terms->add_option("input", f.input, "scene file (.json) or model (.obj); none: the default scene");
  terms->add_option("-o,--output", f.output, "prefix of the files: PREFIX-diffuse.png, ..., PREFIX-sheet.png")
      ->required();
  terms->add_flag("--float", f.floats, "also write each term and the sum unclamped, as PFM");
  terms->add_flag("--boost", f.boost, "in the sheet, brighten faint terms by a power of two (labelled)");
  add_render_flags(terms, f);
  add_define_flag(terms, f);

  CLI::App* brdf = app.add_subcommand("brdf", "plot BRDF lobes f_r(w_in, w_out) with w_in held constant");
  brdf->add_option("--model", f.lobe_models, "blinn-phong, phong or lambert; a list overlays them (default blinn-phong)");
  brdf->add_option("--kd", f.kd, "k_d, or a list (default 0.5)");
  brdf->add_option("--ks", f.ks, "k_s, or a list (default 0.5)");
  brdf->add_option("--ns", f.ns, "n_s, or a list such as 1,10,100 (the default)");
  brdf->add_option("--theta-in", f.theta_in, "angle of w_in from N in degrees, [0, 90), or a list (default 45)");
  brdf->add_flag("--3d", f.three_d, "render each lobe as a 3D surface with glint (PNG)");
  brdf->add_option("-o,--output", f.output, "plot file: .svg or .png (.png or .ppm with --3d)")->required();
  brdf->add_option("--width", f.width, "plot width, or each 3D cell's (default 900, 480)")->check(CLI::Range(64, 16384));
  brdf->add_option("--height", f.height, "plot height, or each 3D cell's (default 460, 360)")
      ->check(CLI::Range(64, 16384));
  brdf->add_option("--threads", f.threads, "worker threads for --3d (default: one per core)")->check(CLI::Range(1, 1024));

  CLI::App* sweep = app.add_subcommand("sweep", "render a grid of a scene with keys varied by JSON path");
  sweep->add_option("input", f.input, "scene file (.json)")->required();
  sweep->add_option("--vary", f.varies,
                    "PATH=v1,v2,...: the first --vary along the columns, the others down the rows")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  sweep->add_option("-o,--output", f.output, "contact sheet, .png or .ppm")->required();
  add_render_flags(sweep, f);
  add_define_flag(sweep, f);

  CLI::App* compare = app.add_subcommand("compare", "renders side by side with their amplified differences");
  compare->add_option("input", f.input, "scene file (.json) or model (.obj); none: the default scene");
  compare->add_option("--by", f.by, "model (blinn-phong vs phong) or shading (flat vs gouraud vs phong, the default)");
  compare->add_option("--amplify", f.amplify, "multiply differences by this (default: as much as fits, up to 64)")
      ->check(CLI::Range(1, 255));
  compare->add_option("-o,--output", f.output, "contact sheet, .png or .ppm")->required();
  add_render_flags(compare, f);
  add_define_flag(compare, f);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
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
    if (terms->parsed()) return run_terms(f);
    if (brdf->parsed()) return run_brdf(f);
    if (sweep->parsed()) return run_sweep(f);
    if (compare->parsed()) return run_compare(f);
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
