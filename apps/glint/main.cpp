// glint's command line: parse flags, call the library, print. Each command
// is a file of its own beside this one.
#include "cli.hpp"

#include "glint/version.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <new>

namespace {

using glint::cli::Flags;

void add_define_flag(CLI::App* app, Flags& f) {
  app->add_option("-D,--define", f.defines, "set a scene key by its JSON path: -D objects[0].material.shininess=40")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
}

void add_render_flags(CLI::App* app, Flags& f) {
  app->add_option("--width", f.width, "image width in pixels (overrides the scene)")->check(CLI::Range(1, 1 << 20));
  app->add_option("--height", f.height, "image height in pixels (overrides the scene)")->check(CLI::Range(1, 1 << 20));
  app->add_option("--scale", f.scale, "multiply the image's width and height by this (after --width, --height)")
      ->check(CLI::Range(1e-3, 1e3));
  app->add_flag("--srgb", f.srgb, "encode the image as an sRGB framebuffer does (GL_FRAMEBUFFER_SRGB)");
  app->add_option("--samples", f.samples,
                  "samples a pixel: 1, or 4 for OpenGL's multisampling (overrides the scene; bare models: 4)");
  app->add_option("--model", f.model, "illumination model: emissive, ambient, lambert, blinn-phong, phong");
  app->add_option("--shading", f.shading, "shading: flat, gouraud, phong, or normals (N as RGB)");
  app->add_option("--color", f.color, "color: rgb (per channel, as OpenGL) or spectral (per wavelength, CIE 1931)");
  app->add_option("--up", f.up, "a bare model's up axis: +Y (default), +Z, -X, ...");
  app->add_option("--view", f.view, "a bare model's view: iso (default), front, back, left, right, top, bottom");
  app->add_option("--crease", f.crease,
                  "a bare model without normals: degrees beyond which faces keep apart normals (default 60)")
      ->check(CLI::Range(0.0, 180.0));
  app->add_option("--threads", f.threads, "worker threads (default: one per core)")->check(CLI::Range(1, 1024));
  app->add_option("--max-memory", f.max_memory,
                  "memory allowed for the image and for each mesh, e.g. 512MiB (default 4GiB)");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace glint::cli;
  CLI::App app{
      "glint: Phong and Blinn-Phong local illumination, rendered as OpenGL does.\n"
      "With no command, renders the built-in default scene to default.png."};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("glint ") + glint::version());
  Flags f;
  CLI::App* render = app.add_subcommand("render", "render a scene file or a bare OBJ model to PNG or PPM");
  render->add_option(
      "input", f.input,
      "scene file (.json) or model (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx); none: the default scene");
  render->add_option("-o,--output", f.output,
                     "output image, .png or .ppm, or - for PNG on standard output (default: default.png)");
  render->add_option("--caption", f.caption, "a caption written under the image (wrapped to its width)");
  add_render_flags(render, f);
  add_define_flag(render, f);
  CLI::App* materials = app.add_subcommand("materials", "list the material presets (\"material\": \"preset:NAME\")");
  CLI::App* bench = app.add_subcommand("bench", "time N frames after one warm-up; last line ms_per_frame: X");
  bench->add_option(
      "input", f.input,
      "scene file (.json) or model (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx); none: the default scene");
  bench->add_option("--frames", f.frames, "frames to time (default 10)")->check(CLI::Range(1, 100000));
  add_render_flags(bench, f);
  add_define_flag(bench, f);

  CLI::App* terms = app.add_subcommand("terms", "write the render split by term: emission, ambient, diffuse, specular");
  terms->add_option(
      "input", f.input,
      "scene file (.json) or model (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx); none: the default scene");
  terms->add_option("-o,--output", f.output, "prefix of the files: PREFIX-diffuse.png, ..., PREFIX-sheet.png")
      ->required();
  terms->add_flag("--float", f.floats, "also write each term and the sum unclamped, as PFM");
  terms->add_flag("--boost", f.boost, "in the sheet, brighten faint terms by a power of two (labelled)");
  add_render_flags(terms, f);
  add_define_flag(terms, f);

  CLI::App* brdf = app.add_subcommand("brdf", "plot BRDF lobes f_r(w_in, w_out) with w_in held constant");
  brdf->add_option("--model", f.lobe_models,
                   "blinn-phong, phong or lambert; a list overlays them (default blinn-phong)");
  brdf->add_option("--kd", f.kd, "k_d, or a list (default 0.5)");
  brdf->add_option("--ks", f.ks, "k_s, or a list (default 0.5)");
  brdf->add_option("--ns", f.ns, "n_s, or a list such as 1,10,100 (the default)");
  brdf->add_option("--theta-in", f.theta_in, "angle of w_in from N in degrees, [0, 90), or a list (default 45)");
  brdf->add_flag("--3d", f.three_d, "render each lobe as a 3D surface with glint (PNG)");
  brdf->add_option("-o,--output", f.output, "plot file: .svg or .png (.png or .ppm with --3d)")->required();
  brdf->add_option("--width", f.width, "plot width, or each 3D cell's (default 900, 480)")
      ->check(CLI::Range(64, 16384));
  brdf->add_option("--height", f.height, "plot height, or each 3D cell's (default 460, 360)")
      ->check(CLI::Range(64, 16384));
  brdf->add_option("--threads", f.threads, "worker threads for --3d (default: one per core)")
      ->check(CLI::Range(1, 1024));

  CLI::App* sweep = app.add_subcommand("sweep", "render a grid of a scene with keys varied by JSON path");
  sweep->add_option("input", f.input, "scene file (.json)")->required();
  sweep->add_option("--vary", f.varies, "[LABEL:]PATH[+PATH...]=v1,v2,...: the first --vary along the columns, the others down the "
                    "rows; PATH+PATH sets both keys to each value")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  sweep->add_option("-o,--output", f.output, "contact sheet, .png or .ppm")->required();
  sweep->add_option("--caption", f.caption, "a caption written under the sheet");
  add_render_flags(sweep, f);
  add_define_flag(sweep, f);

  CLI::App* compare = app.add_subcommand("compare", "renders side by side with their amplified differences");
  compare->add_option(
      "input", f.input,
      "scene file (.json) or model (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx); none: the default scene");
  compare->add_option("--by", f.by,
                      "model (blinn-phong vs phong), shading (flat vs gouraud vs phong, the default) or color (rgb vs "
                      "spectral)");
  compare->add_option("--amplify", f.amplify, "multiply differences by this (default: as much as fits, up to 64)")
      ->check(CLI::Range(1, 255));
  compare->add_option("-o,--output", f.output, "contact sheet, .png or .ppm")->required();
  add_render_flags(compare, f);
  add_define_flag(compare, f);

  CLI::App* spectrum = app.add_subcommand("spectrum",
                                          "plot an object's reflectance, the lights' spectra, their product "
                                          "and the CIE 1931 functions");
  spectrum->add_option(
      "input", f.input,
      "scene file (.json) or model (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx); none: the default scene");
  spectrum->add_option("--object", f.object, "the object, by its index in objects (default 0)");
  spectrum->add_option("-o,--output", f.output, "plot file: .svg or .png")->required();
  spectrum->add_option("--width", f.width, "plot width (default 900)")->check(CLI::Range(64, 16384));
  spectrum->add_option("--height", f.height, "plot height (default 520)")->check(CLI::Range(64, 16384));
  add_define_flag(spectrum, f);

  CLI::App* thumbnail = app.add_subcommand(
      "thumbnail", "a desktop thumbnail (freedesktop spec): a square PNG of a model, transparent around it");
  thumbnail->add_option("input", f.input, "the model (.obj, .stl, .ply, .gltf, .glb, .3ds, .dae, .fbx)")->required();
  thumbnail->add_option("output", f.output, "the thumbnail (.png)")->required();
  thumbnail->add_option("-s,--size", f.size, "the thumbnail's side in pixels (default 256)")
      ->check(CLI::Range(1, 4096));
  thumbnail->add_option("--threads", f.threads, "worker threads (default: one per core)")->check(CLI::Range(1, 1024));
  thumbnail->add_option("--max-memory", f.max_memory, "memory allowed for the model and the image (default 512MiB)");

  CLI::App* batch =
      app.add_subcommand("batch", "render a manifest's items in one process: JSON lines or lines of files and globs");
  batch->add_option("manifest", f.input, "the manifest: one item per line")->required();
  batch->add_option("-o,--output", f.output, "the folder the images (and batch-report.json) go to")->required();
  batch->add_option("--shard", f.shard, "K/N: render only shard K of N (0 <= K < N), for N machines");
  batch->add_flag("--force", f.force, "render items whose output is newer than their inputs too");
  add_render_flags(batch, f);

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
    if (spectrum->parsed()) return run_spectrum(f);
    if (batch->parsed()) return run_batch(f);
    if (thumbnail->parsed()) {
      if (thumbnail->count("--max-memory") == 0) f.max_memory = "512MiB";  // a lower cap for what was downloaded
      return run_thumbnail(f);
    }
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
