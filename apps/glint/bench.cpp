// glint bench: N frames through one Renderer, each stage timed.
#include "cli.hpp"

#include "glint/image.hpp"

#include "platform/platform.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace glint::cli {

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
  std::string name;
  std::FILE* file = glint::platform::create_temporary(std::filesystem::temp_directory_path() / "glint-bench", name);
  if (!file) input_error(std::filesystem::temp_directory_path().string() + ": cannot write a scratch image here");
  std::fclose(file);
  const std::filesystem::path scratch = name + ".png";  // beside the placeholder, which keeps the name taken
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
  std::filesystem::remove(name);
  const double n = f.frames;
  std::printf(
      "frames: %d\ngeometry_ms: %.3f\nbinning_ms: %.3f\nraster_ms: %.3f\nshading_ms: %.3f\nencode_ms: %.3f\n"
      "ms_per_frame: %.3f\n",
      f.frames, sum.geometry / n, sum.binning / n, sum.raster / n, sum.shading / n, encode / n, total / n);
  return 0;
}

}  // namespace glint::cli
