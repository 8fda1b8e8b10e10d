// The SIMD lighting kernel against the scalar definition (glint::shade), on
// every SIMD target compiled in.
#include "render/kernels.hpp"

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <glm/geometric.hpp>

#include <random>

namespace glint {
namespace {

// Runs fn once per compiled SIMD target the CPU supports, that target forced.
template <class Fn>
void for_each_target(Fn fn) {
  for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    fn();
  }
  hwy::SetSupportedTargetsForTest(0);
}

std::vector<Light> test_lights() {
  Light sun, point, spot, dim;
  sun.position = {0.3f, 0.5f, 1.0f, 0.0f};
  sun.ambient = {0.1f, 0.05f, 0.0f, 1.0f};
  point.position = {-2.0f, 1.0f, 0.5f, 1.0f};
  point.diffuse = {0.6f, 0.3f, 0.9f, 1.0f};
  point.linear_attenuation = 0.3f;
  point.quadratic_attenuation = 0.05f;
  spot.position = {0.0f, 3.0f, -1.0f, 2.0f};  // w = 2: the point (0, 1.5, -0.5)
  spot.spot_direction = {0.0f, -1.0f, -0.3f};
  spot.spot_cutoff = 50.0f;
  spot.spot_exponent = 7.0f;
  spot.ambient = {0.05f, 0.05f, 0.05f, 1.0f};
  dim.position = {0.0f, 0.0f, 1.0f, 0.0f};
  dim.enabled = false;
  return {sun, point, spot, dim};
}

TEST(Kernels, ShadePointsMatchesTheScalarDefinition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  constexpr std::size_t n = 301;  // not a multiple of any vector width: the tail is exercised
  std::vector<float> p[3], nn[3];
  for (int k = 0; k < 3; ++k) p[k].resize(n), nn[k].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 normal = Vec3(u(rng), u(rng), u(rng));
    if (i % 7 == 0) normal *= 3.0f;  // unnormalized, as an interpolated normal is
    p[0][i] = 2 * u(rng), p[1][i] = 2 * u(rng), p[2][i] = -3.0f + u(rng);
    nn[0][i] = normal.x, nn[1][i] = normal.y, nn[2][i] = normal.z;
  }
  const auto lights = test_lights();
  std::vector<Light> enabled;
  for (const Light& l : lights)
    if (l.enabled) enabled.push_back(l);
  const KernelLights kernel_lights = make_kernel_lights(lights);
  const Material m{.emission = {0.02f, 0.0f, 0.05f, 1.0f},
                   .ambient = {0.3f, 0.2f, 0.1f, 1.0f},
                   .diffuse = {0.6f, 0.5f, 0.4f, 1.0f},
                   .specular = {0.9f, 0.8f, 0.7f, 1.0f},
                   .shininess = 30.0f};
  for_each_target([&] {
    for (auto model : {IlluminationModel::emissive, IlluminationModel::ambient, IlluminationModel::lambert,
                       IlluminationModel::blinn_phong, IlluminationModel::phong})
      for (int options = 0; options < 8; ++options) {
        const LightModel lm{.ambient = {0.2f, 0.2f, 0.2f, 1.0f},
                            .local_viewer = (options & 1) != 0,
                            .separate_specular = (options & 2) != 0};
        const bool negate = (options & 4) != 0;
        // Whole exponents are squared, the others (12.5, and above 1024) go through exp and log.
        for (float shininess : {0.0f, 1.0f, 30.0f, 12.5f, 1000.0f, 2000.5f}) {
          Material mat = m;
          mat.shininess = shininess;
          std::vector<float> out(6 * n);
          const KernelInput in{p[0].data(),  p[1].data(), p[2].data(), nn[0].data(), nn[1].data(),
                               nn[2].data(), n,           negate,      true};
          shade_points(kernel_lights, make_kernel_material(mat), model, lm, in, out.data());
          for (std::size_t i = 0; i < n; ++i) {
            Vec3 normal = glm::normalize(Vec3(nn[0][i], nn[1][i], nn[2][i]));
            if (negate) normal = -normal;
            const LitColor c = shade(model, mat, enabled, lm, {p[0][i], p[1][i], p[2][i]}, normal);
            for (int ch = 0; ch < 3; ++ch) {
              ASSERT_NEAR(out[ch * n + i], c.primary[ch], 2e-5f)
                  << "model " << int(model) << " options " << options << " point " << i << " channel " << ch;
              ASSERT_NEAR(out[(3 + ch) * n + i], c.secondary[ch], 2e-5f);
            }
          }
        }
      }
  });
}

TEST(Kernels, StampRasterizerFollowsTheFillRuleOnEveryTarget) {
  // A right triangle with legs on sample rows and columns: (0,0), (8,0), (0,8)
  // in pixel indices. Samples on the bottom edge (j = 0) and the left edge
  // (i = 0) are inside; those on the hypotenuse (i + j = 8) are not.
  const std::int32_t X[3] = {0, 8 * 256, 0}, Y[3] = {0, 0, 8 * 256};
  StampTriangle t{};
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    const std::int32_t dx = X[b] - X[a], dy = Y[b] - Y[a];
    t.a[k] = -dy * 256, t.b[k] = dx * 256;
    const bool owns = dy < 0 || (dy == 0 && dx > 0);
    t.c[k] = dy * X[a] - dx * Y[a] - (owns ? 0 : 1);
  }
  t.zc = 0.5f;
  t.x1 = t.y1 = 8;
  t.id = 7;
  for_each_target([&] {
    alignas(64) std::uint32_t depth[64 * 64], ids[64 * 64], block_max[256];
    std::fill(std::begin(depth), std::end(depth), 0xFFFFFFu);
    std::fill(std::begin(ids), std::end(ids), 0xFFFFFFFFu);
    std::fill(std::begin(block_max), std::end(block_max), 0xFFFFFFu);
    ASSERT_TRUE(rasterize_stamps(t, depth, ids, block_max));
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) EXPECT_EQ(ids[tile_index(i, j)] == 7, i + j < 8) << i << "," << j;
    // Drawn again at the same depth, GL_LESS passes nothing.
    EXPECT_FALSE(rasterize_stamps(t, depth, ids, block_max));
  });
}

}  // namespace
}  // namespace glint
