// What glint's commands share: their flags, how inputs are loaded and
// outputs checked, and the one-line errors. One file per command beside it.
#pragma once

#include "glint/render.hpp"
#include "glint/scene.hpp"

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace glint::cli {

struct Flags {
  std::string input;
  std::string output;
  std::optional<int> width, height, threads, samples;
  std::optional<float> scale;           // --scale
  std::string caption;                  // render, sweep --caption
  std::optional<std::string> model, shading, color;
  std::optional<std::string> up, view;  // framing of a bare model
  std::optional<float> crease;          // a bare model's crease angle
  std::string max_memory = "4GiB";
  int frames = 10;
  std::vector<std::string> defines;  // -D PATH=VALUE
  bool srgb = false;                 // --srgb
  bool floats = false;               // terms --float
  bool boost = false;                // terms --boost
  std::vector<std::string> varies;   // sweep --vary
  std::string by = "shading";        // compare --by
  int amplify = 0;                   // compare --amplify
  int object = 0;                    // spectrum --object
  int size = 256;                    // thumbnail --size
  std::optional<std::string> shard;  // batch --shard K/N
  bool force = false;                // batch --force
  // brdf
  std::string lobe_models = "blinn-phong", kd = "0.5", ks = "0.5", ns = "1,10,100", theta_in = "45";
  bool three_d = false;
};

// Prints "glint: error: MESSAGE" and exits with code 2.
[[noreturn]] void input_error(const std::string& message);

// Set by SIGINT / SIGTERM: the render stops and nothing is written.
extern std::atomic<bool> interrupted;
extern "C" void on_signal(int);

// Whether the path names an OBJ model (by its extension).
bool is_obj(const std::string& path);
// The -D overrides, parsed.
std::vector<SceneOverride> overrides(const Flags& f);
// The scene an input names: none (the default scene), a scene file or a bare
// OBJ, loaded on --threads threads (meshes are parsed in parallel).
Scene load_input_on_threads(const Flags& f, Warnings& warnings, std::size_t max_bytes);
// The render options the flags give (--width, --model, --max-memory, ...).
RenderOptions render_options(const Flags& f);
// Exits with an error unless a file can be written at `output`: its folder
// exists, or the nearest folder above it that exists is writable.
void check_directory(const std::string& output);
// Makes the folders above `output` that are missing (before it is written).
void make_parent(const std::string& output);
// The same, and `output` must name a .png or .ppm image.
void check_output(const std::string& output);
void print_warnings(const Warnings& warnings);
// A comma-separated list of numbers in [lo, hi).
std::vector<float> number_list(const std::string& flag, const std::string& text, double lo, double hi);

// The commands; each returns the exit code.
int run_render(const Flags& f);
int run_bench(const Flags& f);
int run_materials();
int run_terms(const Flags& f);
int run_brdf(const Flags& f);
int run_sweep(const Flags& f);
int run_compare(const Flags& f);
int run_spectrum(const Flags& f);
int run_thumbnail(const Flags& f);
int run_batch(const Flags& f);

}  // namespace glint::cli
