// Hostile geometry: none of it crashes or hangs; each case is drawn as OpenGL
// would draw it, skipped, or refused with a clear error.
#include "glint/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace glint {
namespace {

constexpr float nan = std::numeric_limits<float>::quiet_NaN();
constexpr float inf = std::numeric_limits<float>::infinity();

// A scene of one triangle list, emissive red, 64 x 64, seen from z = 5.
Scene scene_of(Mesh mesh, Shading shading = Shading::phong) {
  Scene s;
  s.width = s.height = 64;
  s.shading = shading;
  s.model = IlluminationModel::blinn_phong;
  SceneLight l;
  s.lights = {l};
  Object o;
  o.material.emission = {1, 0, 0, 1};
  o.material.specular = {1, 1, 1, 1};
  o.material.shininess = 1e6f;  // extreme shininess: a pinpoint highlight, no overflow
  o.back_material = o.material;
  o.mesh = std::make_shared<Mesh>(std::move(mesh));
  s.objects = {o};
  return s;
}

// A good triangle covering the middle, then the hostile ones after it.
Mesh with_good_triangle(std::vector<Vec3> extra_positions, std::vector<Vec3> extra_normals = {}) {
  Mesh m;
  m.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  m.normals.assign(3, Vec3(0, 0, 1));
  for (std::size_t i = 0; i < extra_positions.size(); ++i) {
    m.positions.push_back(extra_positions[i]);
    m.normals.push_back(i < extra_normals.size() ? extra_normals[i] : Vec3(0, 0, 1));
  }
  for (std::uint32_t i = 0; i < m.positions.size() / 3 * 3; ++i) m.indices.push_back(i);
  return m;
}

int red_pixels(const Image& img) {
  int n = 0;
  for (std::size_t p = 0; p < img.rgb.size(); p += 3) n += img.rgb[p] == 255;
  return n;
}

class Hostile : public ::testing::TestWithParam<Shading> {};

TEST_P(Hostile, NanAndInfinitePositionsDrawNothingButSpoilNothing) {
  const int good = red_pixels(render(scene_of(with_good_triangle({}), GetParam())));
  ASSERT_GT(good, 100);
  for (const Vec3 bad : {Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3(-inf, -inf, 0), Vec3(0, 0, nan)}) {
    const Image img = render(scene_of(with_good_triangle({bad, {1, 1, 0}, {0, 1, 1}}), GetParam()));
    EXPECT_EQ(red_pixels(img), good);
  }
}

TEST_P(Hostile, NanNormalsAndZeroNormalsDoNotCrash) {
  const Mesh m =
      with_good_triangle({{-1, 0, 0.5f}, {1, 0, 0.5f}, {0, 2, 0.5f}}, {Vec3(nan, 0, 0), Vec3(0), Vec3(inf, 0, 0)});
  const Image img = render(scene_of(m, GetParam()));
  EXPECT_EQ(img.width, 64);
}

TEST_P(Hostile, DegenerateTrianglesDrawNothing) {
  Mesh m;
  m.positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {-1, -1, 0}, {0, 0, 0}, {1, 1, 0}, {0.3f, 0.3f, 0}};
  m.normals.assign(m.positions.size(), Vec3(0, 0, 1));
  m.indices = {0, 1, 2, 3, 4, 5, 6, 6, 6, 3, 3, 5};  // a point, a line, repeated vertices
  EXPECT_EQ(red_pixels(render(scene_of(m, GetParam()))), 0);
}

TEST_P(Hostile, VerticesFarOutsideTheViewAndBehindTheEye) {
  // A big triangle through the whole view is clipped to the guard band and covers it all.
  const Mesh big = with_good_triangle({{-1e4f, -1e4f, 0}, {1e4f, -1e4f, 0}, {0, 1e4f, 0}});
  EXPECT_EQ(red_pixels(render(scene_of(big, GetParam()))), 64 * 64);
  // At 1e30, float clip coordinates cannot place the clipped edges (Mesa's
  // llvmpipe draws a different part of the view too): it must not crash, nor
  // spoil the good triangle drawn before it.
  const int good = red_pixels(render(scene_of(with_good_triangle({}), GetParam())));
  const Mesh far = with_good_triangle({{-1e30f, -1e30f, 0}, {1e30f, -1e30f, 0}, {0, 1e30f, 0}});
  EXPECT_GE(red_pixels(render(scene_of(far, GetParam()))), good);
  // A triangle through the eye plane is clipped at the near plane.
  const Mesh through = with_good_triangle({{-1, -1, 0}, {1, -1, 0}, {0, 0, 20}});  // z = 20 is behind the eye at 5
  EXPECT_GE(red_pixels(render(scene_of(through, GetParam()))), 100);
}

TEST_P(Hostile, EmptyMeshesAndLightsInsideTheSurface) {
  EXPECT_EQ(red_pixels(render(scene_of(Mesh{}, GetParam()))), 0);
  Scene s = scene_of(make_sphere(1.0f, 16, 8), GetParam());
  s.lights[0].light.position = {0, 0, 0, 1};  // at the centre, inside
  s.lights[0].light.quadratic_attenuation = 1.0f;
  EXPECT_EQ(render(s).width, 64);
}

INSTANTIATE_TEST_SUITE_P(Shadings, Hostile, ::testing::Values(Shading::flat, Shading::gouraud, Shading::phong),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(HostileMesh, MalformedMeshesAreRefused) {
  Mesh bad_index = with_good_triangle({});
  bad_index.indices[1] = 99;
  EXPECT_THROW(render(scene_of(bad_index)), InputError);
  Mesh few_normals = with_good_triangle({});
  few_normals.normals.pop_back();
  EXPECT_THROW(render(scene_of(few_normals)), InputError);
  Mesh ragged = with_good_triangle({});
  ragged.indices.push_back(0);
  try {
    render(scene_of(ragged));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.describe().find("not a multiple of 3 at objects[0]"), std::string::npos) << e.describe();
  }
}

TEST_P(Hostile, AnIndexPastTheVerticesNamesTheFirstSuchTriangle) {
  // Two bad triangles far apart in a large mesh, so that threads meet them in
  // any order; the error names the first, on any thread count.
  Scene scene = scene_of(make_sphere(1.0f, 400, 200), GetParam());
  Object second = scene.objects[0];
  Mesh bad = *second.mesh;
  ASSERT_GT(bad.triangle_count(), 100000u);
  bad.indices[3 * 90000 + 2] = 7000000;
  bad.indices[3 * 40000 + 1] = 5000000;
  second.mesh = std::make_shared<Mesh>(std::move(bad));
  scene.objects.push_back(second);
  const std::string expected = "the mesh's triangle 40000 refers to vertex 5000000 of " +
                               std::to_string(second.mesh->positions.size()) + " at objects[1]";
  for (const int threads : {1, 2, 5}) {
    RenderOptions options;
    options.threads = threads;
    Renderer renderer;
    Image image;
    try {
      renderer.render(scene, options, image);
      ADD_FAILURE() << "rendered with a bad index on " << threads << " threads";
    } catch (const InputError& e) {
      EXPECT_NE(e.describe().find(expected), std::string::npos) << e.describe();
    }
    EXPECT_TRUE(image.rgb.empty()) << "no image is written";
    // The same renderer draws a good scene afterwards.
    EXPECT_EQ(red_pixels(renderer.render(scene_of(with_good_triangle({}), GetParam()), options)),
              red_pixels(render(scene_of(with_good_triangle({}), GetParam()))));
  }
}

TEST(HostileMesh, CancellingStopsARender) {
  std::atomic<bool> cancel{true};
  RenderOptions options;
  options.cancel = &cancel;
  EXPECT_THROW(render(scene_of(make_sphere(1.0f, 64, 32)), options), Cancelled);
}

}  // namespace
}  // namespace glint
