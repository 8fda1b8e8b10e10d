// How a frame's cost grows, glint and llvmpipe side by side in one run:
//   glint_growth [--frames N] BUNNY_SCENE.json
// 1. Against the triangle count: UV spheres of 1k to 4M triangles, the same
//    size in a 1920x1080 frame (the same pixels covered), phong, the lights
//    of BUNNY_SCENE.
// 2. Against the resolution: BUNNY_SCENE from 512x512 to 3840x2160.
// Each row: both frame times (means of N frames after a warm-up; llvmpipe
// drawing from buffer objects), the ratio, and each one's cost per triangle
// and per covered pixel. Then glint's stages beside the limit line: the
// lighting kernel alone over the frame's covered pixels (as many points,
// on all threads), and the time to read the mesh's arrays once (positions,
// normals, indices, summed on all threads): what the machine allows each
// stage, at least.
#include "reference/gl_reference.hpp"
#include "render/kernels.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using clock_type = std::chrono::steady_clock;

double ms_since(clock_type::time_point start) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - start).count();
}

// Pixels something is drawn on: the render with a transparent background.
std::size_t covered_pixels(const glint::Scene& scene, const glint::RenderOptions& options) {
  glint::Scene s = scene;
  s.background.a = 0.0f;
  const glint::Image image = glint::render(s, options);
  return static_cast<std::size_t>(std::count(image.alpha.begin(), image.alpha.end(), std::uint8_t{255}));
}

struct Row {
  std::string name;
  std::size_t triangles = 0, pixels = 0;
  double glint_ms = 0, mesa_ms = 0;
  glint::RenderTimings stages;       // glint's best frame, by stage
  double light_ms = 0, read_ms = 0;  // the limit line
};

// The lighting kernel over n points of the scene's material and lights, on all threads.
double lighting_alone_ms(const glint::Scene& scene, std::size_t n) {
  const glint::KernelLights lights = glint::make_kernel_lights(glint::eye_space_lights(scene));
  const glint::KernelMaterial material = glint::make_kernel_material(scene.objects.at(0).material);
  std::vector<float> soa(6 * n + 16), out(6 * n + 16);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    soa[i] = u(rng), soa[n + i] = u(rng), soa[2 * n + i] = -10.0f + u(rng);
    const glint::Vec3 normal = glm::normalize(glint::Vec3(u(rng), u(rng), 1.0f));
    soa[3 * n + i] = normal.x, soa[4 * n + i] = normal.y, soa[5 * n + i] = normal.z;
  }
  std::vector<std::uint32_t> packed(n + 16);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto start = clock_type::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      const std::size_t b = r.begin(), m = r.size();
      glint::KernelInput in{
          &soa[b], &soa[n + b], &soa[2 * n + b], &soa[3 * n + b], &soa[4 * n + b], &soa[5 * n + b], m, false,
          true,    true};
      in.packed = &packed[b];
      thread_local std::vector<float> rgb;
      rgb.resize(6 * m + 16);
      glint::shade_points(lights, material, scene.model, scene.light_model, in, rgb.data());
    });
    best = std::min(best, ms_since(start));
  }
  return best;
}

// Reading the scene's meshes once: every byte of positions, normals and indices summed, on all threads.
double read_once_ms(const glint::Scene& scene) {
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto start = clock_type::now();
    std::uint64_t sum = 0;
    for (const glint::Object& o : scene.objects) {
      const glint::Mesh& m = *o.mesh;
      const auto words = [&](const void* data, std::size_t bytes) {
        const auto* w = static_cast<const std::uint32_t*>(data);
        return tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, bytes / 4, 1 << 16), std::uint64_t{0},
            [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t acc) {
              for (std::size_t i = r.begin(); i < r.end(); ++i) acc += w[i];
              return acc;
            },
            std::plus<>());
      };
      sum += words(m.positions.data(), m.positions.size() * sizeof(glint::Vec3));
      sum += words(m.normals.data(), m.normals.size() * sizeof(glint::Vec3));
      sum += words(m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
    }
    best = std::min(best, ms_since(start));
    if (sum == 42) std::printf(" ");  // keeps the reads
  }
  return best;
}

Row measure(const std::string& name, const glint::Scene& scene, const glint::RenderOptions& options, int frames) {
  Row row;
  row.name = name;
  for (const glint::Object& o : scene.objects) row.triangles += o.mesh->triangle_count();
  row.pixels = covered_pixels(scene, options);
  glint::reference::render_gl_timed(scene, options, frames, &row.mesa_ms);
  glint::Renderer renderer;
  glint::Image image;
  renderer.render(scene, options, image);  // warm-up
  const auto start = clock_type::now();
  for (int f = 0; f < frames; ++f) renderer.render(scene, options, image);
  row.glint_ms = ms_since(start) / frames;
  double best = 1e300;
  for (int f = 0; f < 3; ++f) {
    glint::RenderTimings t;
    renderer.render(scene, options, image, &t);
    const double total = t.geometry + t.binning + t.raster + t.shading;
    if (total < best) best = total, row.stages = t;
  }
  row.light_ms = lighting_alone_ms(scene, std::max<std::size_t>(row.pixels, 1));
  row.read_ms = read_once_ms(scene);
  return row;
}

void print(const std::vector<Row>& rows) {
  std::printf("%-18s %10s %10s %9s %9s %7s %9s %9s %9s %9s\n", "", "triangles", "covered", "glint_ms", "mesa_ms",
              "ratio", "glint_ns/t", "mesa_ns/t", "glint_ns/px", "mesa_ns/px");
  for (const Row& r : rows)
    std::printf("%-18s %10zu %10zu %9.2f %9.2f %6.1fx %9.2f %9.2f %9.2f %9.2f\n", r.name.c_str(), r.triangles, r.pixels,
                r.glint_ms, r.mesa_ms, r.mesa_ms / r.glint_ms, 1e6 * r.glint_ms / double(r.triangles),
                1e6 * r.mesa_ms / double(r.triangles), 1e6 * r.glint_ms / double(std::max<std::size_t>(r.pixels, 1)),
                1e6 * r.mesa_ms / double(std::max<std::size_t>(r.pixels, 1)));
  std::printf(
      "glint's stages (best of 3 frames, ms) beside the limit line: lighting alone over the covered pixels, "
      "reading the mesh once\n");
  std::printf("%-18s %9s %9s %9s %9s | %11s %11s %13s %13s\n", "", "geometry", "binning", "raster", "shading",
              "lighting", "read_mesh", "shading/limit", "geom+bin/read");
  for (const Row& r : rows)
    std::printf("%-18s %9.2f %9.2f %9.2f %9.2f | %11.3f %11.3f %12.1fx %12.1fx\n", r.name.c_str(), r.stages.geometry,
                r.stages.binning, r.stages.raster, r.stages.shading, r.light_ms, r.read_ms,
                r.stages.shading / r.light_ms, (r.stages.geometry + r.stages.binning) / r.read_ms);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 5;
  std::string bunny;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else
      bunny = argv[i];
  }
  if (bunny.empty()) {
    std::fprintf(stderr, "usage: glint_growth [--frames N] BUNNY_SCENE.json\n");
    return 2;
  }
  try {
    const glint::Scene base = glint::load_scene(bunny);
    std::printf(
        "frame time against the triangle count: a UV sphere of radius 1.2 filling the same pixels at "
        "1920x1080, phong, %d frames\n",
        frames);
    std::vector<Row> rows;
    for (const int k : {1, 4, 16, 64, 256, 1024, 4096}) {
      // 2 slices x stacks triangles, stacks = slices / 2: slices = sqrt(k * 1024).
      const int slices = static_cast<int>(std::lround(std::sqrt(double(k) * 1024.0)));
      glint::Scene s = base;
      s.objects.resize(1);
      s.objects[0].mesh = std::make_shared<const glint::Mesh>(glint::make_sphere(1.2f, slices, slices / 2));
      s.objects[0].transform.clear();
      s.camera.eye = {0.0f, 0.0f, 4.0f}, s.camera.target = {0.0f, 0.0f, 0.0f}, s.camera.up = {0.0f, 1.0f, 0.0f};
      s.camera.near_plane = 1.0f, s.camera.far_plane = 10.0f;
      rows.push_back(measure(std::to_string(k) + "k sphere", s, {}, k >= 1024 ? std::min(frames, 3) : frames));
    }
    print(rows);
    std::printf("\nframe time against the resolution: %s\n", bunny.c_str());
    rows.clear();
    for (const auto& [w, h] : {std::pair{512, 512}, {1280, 720}, {1920, 1080}, {2560, 1440}, {3840, 2160}})
      rows.push_back(measure(std::to_string(w) + "x" + std::to_string(h), base, {.width = w, .height = h}, frames));
    print(rows);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glint_growth: %s\n", e.what());
    return 1;
  }
}
