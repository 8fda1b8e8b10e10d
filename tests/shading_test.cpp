// Each term of the lighting equation against its closed form.
#include "glint/shading.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace glint {
namespace {

const Vec3 up{0.0f, 0.0f, 1.0f};

Vec3 direction(float degrees_from_z, float azimuth_degrees = 0.0f) {
  const float t = glm::radians(degrees_from_z), p = glm::radians(azimuth_degrees);
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

TEST(Shading, PowOfZeroExponentIsOne) {
  EXPECT_EQ(gl_pow(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(gl_pow(0.3f, 0.0f), 1.0f);
  EXPECT_EQ(gl_pow(0.0f, 5.0f), 0.0f);
  EXPECT_FLOAT_EQ(gl_pow(0.5f, 3.0f), 0.125f);
}

TEST(Shading, LambertIsCosineAndZeroFromBehind) {
  for (float a = 0.0f; a < 90.0f; a += 7.5f) EXPECT_NEAR(lambert(up, direction(a)), std::cos(glm::radians(a)), 1e-6f);
  EXPECT_EQ(lambert(up, direction(120.0f)), 0.0f);
  EXPECT_EQ(lambert(up, -up), 0.0f);
}

TEST(Shading, BlinnPhongPeaksWhereHalfVectorIsNormal) {
  // Light at 40 degrees on one side, viewer at 40 on the other: H = N.
  const Vec3 l = direction(40.0f, 0.0f), v = direction(40.0f, 180.0f);
  EXPECT_NEAR(blinn_phong_specular(up, l, v, 50.0f), 1.0f, 1e-5f);
  // Moving the viewer away from the mirror direction lowers it monotonically.
  float previous = 1.0f;
  for (float a = 45.0f; a < 85.0f; a += 5.0f) {
    const float s = blinn_phong_specular(up, l, direction(a, 180.0f), 50.0f);
    EXPECT_LT(s, previous);
    previous = s;
  }
  // Closed form: (N.H)^n.
  const Vec3 v2 = direction(10.0f, 180.0f);
  const float n_dot_h = glm::dot(up, glm::normalize(l + v2));
  EXPECT_NEAR(blinn_phong_specular(up, l, v2, 20.0f), std::pow(n_dot_h, 20.0f), 1e-5f);
}

TEST(Shading, PhongPeaksWhereReflectionIsViewer) {
  const Vec3 l = direction(30.0f, 90.0f), r = direction(30.0f, 270.0f);
  EXPECT_NEAR(phong_specular(up, l, r, 80.0f), 1.0f, 1e-5f);
  // (R.V)^n with R.V = cos of the angle between them.
  const Vec3 v = direction(50.0f, 270.0f);
  EXPECT_NEAR(phong_specular(up, l, v, 10.0f), std::pow(std::cos(glm::radians(20.0f)), 10.0f), 1e-5f);
}

TEST(Shading, BRemovesLightFromBelow) {
  const Vec3 below = direction(100.0f), viewer = direction(80.0f, 180.0f);
  EXPECT_EQ(blinn_phong_specular(up, below, viewer, 1.0f), 0.0f);
  EXPECT_EQ(phong_specular(up, below, viewer, 1.0f), 0.0f);
  // Even with shininess 0, whose power is 1, there is no specular from below.
  EXPECT_EQ(blinn_phong_specular(up, below, viewer, 0.0f), 0.0f);
  EXPECT_EQ(blinn_phong_specular(up, direction(30.0f), viewer, 0.0f), 1.0f);
}

TEST(Shading, SpotFactorIsZeroOutsideAndCosPowerInside) {
  Light spot;
  spot.position = {0.0f, 0.0f, 0.0f, 1.0f};
  spot.spot_direction = {0.0f, 0.0f, -2.0f};  // need not be unit
  spot.spot_cutoff = 30.0f;
  spot.spot_exponent = 8.0f;
  // to_light points from the surface to the light: -to_light is the ray.
  const auto factor = [&](float degrees) { return spot_factor(spot, -direction(180.0f - degrees)); };
  EXPECT_EQ(factor(30.5f), 0.0f);
  EXPECT_GT(factor(29.5f), 0.0f);
  EXPECT_NEAR(factor(0.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(factor(20.0f), std::pow(std::cos(glm::radians(20.0f)), 8.0f), 1e-5f);
  spot.spot_cutoff = 180.0f;
  EXPECT_EQ(factor(120.0f), 1.0f);
}

TEST(Shading, AttenuationAtKnownDistance) {
  Light point;
  point.position = {0.0f, 0.0f, 4.0f, 1.0f};
  point.constant_attenuation = 0.5f;
  point.linear_attenuation = 0.25f;
  point.quadratic_attenuation = 0.125f;
  EXPECT_FLOAT_EQ(attenuation(point, 4.0f), 1.0f / (0.5f + 1.0f + 2.0f));
  // The whole diffuse term scales by it: N.L = 1 at distance 4.
  const Material m{.ambient = {0, 0, 0, 1}, .diffuse = {1, 1, 1, 1}};
  const LightModel no_ambient{.ambient = {0, 0, 0, 1}};
  const ShadeTerms t = shade_terms(IlluminationModel::lambert, m, std::span(&point, 1), no_ambient, Vec3(0.0f), up);
  EXPECT_NEAR(t.diffuse.r, 1.0f / 3.5f, 1e-6f);
}

TEST(Shading, DirectionalLightsIgnoreAttenuationAndSpot) {
  Light sun;
  sun.position = {0.0f, 0.0f, 1.0f, 0.0f};
  sun.constant_attenuation = 10.0f;
  sun.quadratic_attenuation = 3.0f;
  sun.spot_cutoff = 5.0f;
  sun.spot_direction = {1.0f, 0.0f, 0.0f};
  EXPECT_EQ(attenuation(sun, 100.0f), 1.0f);
  EXPECT_EQ(spot_factor(sun, up), 1.0f);
  const Material m{.diffuse = {0.5f, 0.5f, 0.5f, 1.0f}};
  const ShadeTerms t =
      shade_terms(IlluminationModel::lambert, m, std::span(&sun, 1), LightModel{}, Vec3(0.0f, 0.0f, -50.0f), up);
  EXPECT_FLOAT_EQ(t.diffuse.g, 0.5f);
}

TEST(Shading, TermsSumToTheColorBeforeClamping) {
  Light a, b;
  a.position = {1.0f, 2.0f, 3.0f, 1.0f};
  a.ambient = {0.1f, 0.2f, 0.3f, 1.0f};
  b.position = {-1.0f, 0.5f, 1.0f, 0.0f};
  b.diffuse = {0.3f, 0.6f, 0.9f, 1.0f};
  const Light lights[] = {a, b};
  const Material m{.emission = {0.05f, 0.0f, 0.1f, 1.0f},
                   .ambient = {0.3f, 0.2f, 0.1f, 1.0f},
                   .diffuse = {0.4f, 0.5f, 0.6f, 0.7f},
                   .specular = {0.9f, 0.8f, 0.7f, 1.0f},
                   .shininess = 16.0f};
  const LightModel lm{.ambient = {0.2f, 0.2f, 0.2f, 1.0f}, .local_viewer = true};
  const Vec3 p{0.1f, -0.2f, -3.0f}, n = glm::normalize(Vec3(0.2f, 0.3f, 1.0f));
  const ShadeTerms t = shade_terms(IlluminationModel::blinn_phong, m, lights, lm, p, n);
  EXPECT_EQ(t.emission, Vec3(m.emission));
  // Ambient: k_a I_La + sum att_j k_a I_La,j; light a's attenuation is (1,0,0), b has no ambient.
  EXPECT_NEAR(t.ambient.b, 0.1f * 0.2f + 0.1f * 0.3f, 1e-6f);
  const LitColor c = lit_color(t, lm);
  const Vec3 sum = glm::clamp(t.sum(), Vec3(0.0f), Vec3(1.0f));
  EXPECT_NEAR(c.primary.r, sum.r, 1e-6f);
  EXPECT_NEAR(c.primary.g, sum.g, 1e-6f);
  EXPECT_FLOAT_EQ(c.primary.a, 0.7f);  // alpha is k_d's
  // Each model is the one before plus one more term.
  const auto term = [&](IlluminationModel model) { return shade_terms(model, m, lights, lm, p, n); };
  EXPECT_EQ(term(IlluminationModel::emissive).sum(), Vec3(m.emission));
  EXPECT_EQ(term(IlluminationModel::ambient).diffuse, Vec3(0.0f));
  EXPECT_EQ(term(IlluminationModel::lambert).specular, Vec3(0.0f));
  EXPECT_EQ(term(IlluminationModel::lambert).diffuse, t.diffuse);
}

TEST(Shading, SeparateSpecularClampsEachPart) {
  ShadeTerms t;
  t.diffuse = {1.5f, 0.2f, -0.5f};
  t.specular = {0.5f, 1.4f, 0.3f};
  const LitColor single = lit_color(t, LightModel{});
  EXPECT_EQ(Vec3(single.primary), Vec3(1.0f, 1.0f, 0.0f));  // clamp(-0.2) = 0
  const LitColor separate = lit_color(t, LightModel{.separate_specular = true});
  EXPECT_EQ(Vec3(separate.primary), Vec3(1.0f, 0.2f, 0.0f));
  EXPECT_EQ(separate.secondary, Vec3(0.5f, 1.0f, 0.3f));
  EXPECT_EQ(Vec3(separate.combined()), Vec3(1.0f, 1.0f, 0.3f));
}

TEST(Shading, LocalViewerChangesTheHighlight) {
  EXPECT_EQ(to_viewer(Vec3(3.0f, 0.0f, -4.0f), LightModel{}), up);
  const Vec3 v = to_viewer(Vec3(3.0f, 0.0f, -4.0f), LightModel{.local_viewer = true});
  EXPECT_NEAR(v.x, -0.6f, 1e-6f);
  EXPECT_NEAR(v.z, 0.8f, 1e-6f);
}

TEST(Shading, DisabledLightsContributeNothing) {
  Light l;
  l.enabled = false;
  const Material m{.specular = {1, 1, 1, 1}};
  const ShadeTerms t = shade_terms(IlluminationModel::blinn_phong, m, std::span(&l, 1),
                                   LightModel{.ambient = {0, 0, 0, 1}}, Vec3(0.0f), up);
  EXPECT_EQ(t.sum(), Vec3(0.0f));
}

TEST(Shading, BrdfIsTheDiffuseAndSpecularPart) {
  const Material m{.diffuse = {0.5f, 0.4f, 0.3f, 1.0f}, .specular = {0.2f, 0.2f, 0.2f, 1.0f}, .shininess = 10.0f};
  const Vec3 in = direction(30.0f), out = direction(30.0f, 180.0f);
  const Vec3 f = brdf(IlluminationModel::blinn_phong, m, up, in, out);
  EXPECT_NEAR(f.r, 0.5f * std::cos(glm::radians(30.0f)) + 0.2f, 1e-5f);
  EXPECT_EQ(brdf(IlluminationModel::blinn_phong, m, up, direction(100.0f), out), Vec3(0.0f));
  // Reciprocity of the Blinn-Phong specular lobe: swapping in and out keeps f_s.
  EXPECT_NEAR(blinn_phong_specular(up, direction(20, 10), direction(50, 200), 8.0f),
              blinn_phong_specular(up, direction(50, 200), direction(20, 10), 8.0f), 1e-6f);
}

TEST(Shading, ModelNamesRoundTrip) {
  for (auto m : {IlluminationModel::emissive, IlluminationModel::ambient, IlluminationModel::lambert,
                 IlluminationModel::blinn_phong, IlluminationModel::phong})
    EXPECT_EQ(illumination_model_from_string(to_string(m)), m);
  EXPECT_FALSE(illumination_model_from_string("blinn"));
}

}  // namespace
}  // namespace glint
