// Micro-benchmarks of the hot kernels: the SIMD lighting kernel against the
// scalar definition, and a whole small render.
#include "glint/render.hpp"
#include "render/kernels.hpp"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <random>

namespace {

struct Points {
  std::vector<float> p[3], n[3], out;
  explicit Points(std::size_t count) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (auto* v : {p, n})
      for (int k = 0; k < 3; ++k) v[k].resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const glint::Vec3 normal = glm::normalize(glint::Vec3(u(rng), u(rng), 1.0f));
      p[0][i] = u(rng), p[1][i] = u(rng), p[2][i] = -3.0f + u(rng);
      n[0][i] = normal.x, n[1][i] = normal.y, n[2][i] = normal.z;
    }
    out.resize(6 * count);
  }
};

std::vector<glint::Light> three_lights() {
  glint::Light sun, point, spot;
  sun.position = {0.3f, 0.5f, 1.0f, 0.0f};
  point.position = {-2.0f, 1.0f, 0.0f, 1.0f};
  point.linear_attenuation = 0.1f;
  spot.position = {0.0f, 3.0f, -2.0f, 1.0f};
  spot.spot_direction = {0.0f, -1.0f, 0.0f};
  spot.spot_cutoff = 30.0f;
  spot.spot_exponent = 8.0f;
  return {sun, point, spot};
}

const glint::Material plastic{
    .diffuse = {0.7f, 0.2f, 0.2f, 1.0f}, .specular = {0.5f, 0.5f, 0.5f, 1.0f}, .shininess = 40.0f};

void BM_ShadePointsSimd(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  Points pts(count);
  const auto lights = glint::make_kernel_lights(three_lights());
  const auto material = glint::make_kernel_material(plastic);
  const glint::KernelInput in{pts.p[0].data(), pts.p[1].data(), pts.p[2].data(),
                              pts.n[0].data(), pts.n[1].data(), pts.n[2].data(),
                              count,           false,           true};
  for (auto _ : state) {
    glint::shade_points(lights, material, glint::IlluminationModel::blinn_phong, glint::LightModel{}, in,
                        pts.out.data());
    benchmark::DoNotOptimize(pts.out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_ShadePointsSimd)->Arg(4096);

void BM_ShadeScalar(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0));
  Points pts(count);
  const auto lights = three_lights();
  for (auto _ : state) {
    for (std::size_t i = 0; i < count; ++i) {
      const auto c = glint::shade(glint::IlluminationModel::blinn_phong, plastic, lights, glint::LightModel{},
                                  {pts.p[0][i], pts.p[1][i], pts.p[2][i]}, {pts.n[0][i], pts.n[1][i], pts.n[2][i]});
      benchmark::DoNotOptimize(c);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}
BENCHMARK(BM_ShadeScalar)->Arg(4096);

void BM_RenderDefaultScene(benchmark::State& state) {
  const glint::Scene scene = glint::default_scene();
  for (auto _ : state) benchmark::DoNotOptimize(glint::render(scene, {.width = 512, .height = 512}));
}
BENCHMARK(BM_RenderDefaultScene)->Unit(benchmark::kMillisecond);

}  // namespace
