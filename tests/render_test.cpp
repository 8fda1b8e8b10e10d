// The renderer: GL's matrices, the fill rule, clipping, depth, threads; and PNG output.
#include "glint/render.hpp"
#include "glint/image.hpp"
#include "glint/terms.hpp"
#include "glint/threads.hpp"
#include "util/threads.hpp"

#include "scratch.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <thread>
#include <tuple>

namespace glint {
namespace {

void expect_near(const Mat4& a, const Mat4& b, float eps = 1e-5f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], eps) << "column " << c << " row " << r;
}

// run_on_threads: glint's parallel work inside it gets that many threads,
// more than the cores included, and what it throws comes out.
// Built without threads, everything runs on the calling thread alone.
// The front axis scene_for_model gives a model with this up axis.
Vec3 front_of(Vec3 up) {
  if (up.z > 0.5f) return {0, -1, 0};
  if (up.z < -0.5f) return {0, 1, 0};
  return {0, 0, 1};
}

// "f 1//1 2//2 3//3" as "f 1 2 3".
std::string strip_normals(const std::string& face) {
  std::string out;
  for (std::size_t i = 0; i < face.size(); ++i) {
    if (face[i] == '/') {
      while (i < face.size() && face[i] != ' ') ++i;
      if (i < face.size()) out += ' ';
      continue;
    }
    out += face[i];
  }
  return out;
}

TEST(Threads, RunOnThreadsSetsTheCountAndRethrows) {
  int seen = 0;
  const auto expected = [](int n) { return GLINT_THREADS ? n : 1; };
  run_on_threads(5, [&] { seen = current_concurrency(); });
  EXPECT_EQ(seen, expected(5));
  run_on_threads(1, [&] { seen = current_concurrency(); });
  EXPECT_EQ(seen, 1);
  run_on_threads(0, [&] { seen = current_concurrency(); });
  EXPECT_EQ(seen, expected(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))));
  EXPECT_THROW(run_on_threads(2, [] { throw InputError("x.obj", "bad"); }), InputError);
}

// The loops the stages run in: every item exactly once, on any thread count
// and built without threads; a task's exception comes out of wait().
TEST(Threads, LoopsCoverEveryItemOnceAndTasksRethrow) {
  for (int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    std::vector<std::atomic<int>> each(1000), ranges(10007);
    Arena arena(threads);
    arena.execute([&] {
      parallel_each(0, each.size(), [&](std::size_t i) { ++each[i]; });
      parallel_ranges(0, ranges.size(), 64, [&](std::size_t begin, std::size_t end) {
        EXPECT_LT(begin, end);
        for (std::size_t i = begin; i < end; ++i) ++ranges[i];
      });
      parallel_each(5, 5, [&](std::size_t) { ADD_FAILURE() << "an empty range ran"; });
      parallel_ranges(7, 7, 1, [&](std::size_t, std::size_t) { ADD_FAILURE() << "an empty range ran"; });
    });
    for (const auto& n : each) ASSERT_EQ(n.load(), 1);
    for (const auto& n : ranges) ASSERT_EQ(n.load(), 1);

    std::atomic<int> ran{0};
    TaskGroup group;
    for (int k = 0; k < 8; ++k) group.run([&] { ++ran; });
    group.wait();
    EXPECT_EQ(ran.load(), 8);
    TaskGroup failing;
    failing.run([] { throw InputError("x.obj", "bad"); });
    EXPECT_THROW(failing.wait(), InputError);
  }
}

TEST(Transform, LookAtIsGluLookAt) {
  Camera cam;
  cam.eye = {1, 2, 3};
  cam.target = {4, 6, 3};
  cam.up = {0, 0, 1};
  const Mat4 m = eye_from_world(cam);
  // The eye goes to the origin, the target onto -z, up onto +y.
  const Vec4 eye = m * Vec4(cam.eye, 1.0f), target = m * Vec4(cam.target, 1.0f);
  EXPECT_NEAR(glm::length(Vec3(eye)), 0.0f, 1e-5f);
  EXPECT_NEAR(target.x, 0.0f, 1e-5f);
  EXPECT_NEAR(target.y, 0.0f, 1e-5f);
  EXPECT_NEAR(target.z, -5.0f, 1e-5f);
  const Vec4 up = m * Vec4(0, 0, 1, 0);
  EXPECT_NEAR(up.y, 1.0f, 1e-6f);
}

TEST(Transform, PerspectiveAndOrthoAreGlus) {
  Camera cam;
  cam.fovy = 60.0f;
  cam.near_plane = 1.0f;
  cam.far_plane = 10.0f;
  const float f = 1.0f / std::tan(glm::radians(30.0f)), aspect = 2.0f;
  Mat4 expected(0.0f);
  expected[0][0] = f / aspect;
  expected[1][1] = f;
  expected[2][2] = (10.0f + 1.0f) / (1.0f - 10.0f);
  expected[2][3] = -1.0f;
  expected[3][2] = 2.0f * 10.0f * 1.0f / (1.0f - 10.0f);
  expect_near(clip_from_eye(cam, aspect), expected);
  cam.orthographic_height = 4.0f;
  Mat4 ortho(1.0f);
  ortho[0][0] = 2.0f / (4.0f * aspect);
  ortho[1][1] = 2.0f / 4.0f;
  ortho[2][2] = -2.0f / 9.0f;
  ortho[3][2] = -11.0f / 9.0f;
  expect_near(clip_from_eye(cam, aspect), ortho);
}

TEST(Transform, StepsComposeAsGlCalls) {
  // glTranslate then glRotate: a point is rotated first, then translated.
  const Mat4 m = world_from_object({{TransformStep::Kind::translate, {5, 0, 0}},
                                    {TransformStep::Kind::rotate, {90, 0, 0, 2}},  // axis normalized
                                    {TransformStep::Kind::scale, {2, 1, 1}}});
  const Vec4 p = m * Vec4(1, 0, 0, 1);  // scaled to (2,0,0), rotated to (0,2,0), moved to (5,2,0)
  EXPECT_NEAR(p.x, 5.0f, 1e-5f);
  EXPECT_NEAR(p.y, 2.0f, 1e-5f);
  // A row-major matrix: the translation is the last column of its rows.
  const Mat4 t = world_from_object({{TransformStep::Kind::matrix, {1, 0, 0, 7, 0, 1, 0, 8, 0, 0, 1, 9, 0, 0, 0, 1}}});
  EXPECT_EQ(t * Vec4(0, 0, 0, 1), Vec4(7, 8, 9, 1));
}

TEST(Transform, NormalsUseTheInverseTranspose) {
  const Mat4 m = world_from_object({{TransformStep::Kind::scale, {4, 1, 1}}});
  // The plane x + y = 0 has normal (1,1,0); after scaling x by 4 its tangent
  // (1,-1,0) becomes (4,-1,0) and the normal must stay perpendicular to it.
  const Vec3 n = normal_matrix(m) * Vec3(1, 1, 0);
  EXPECT_NEAR(glm::dot(n, Vec3(4, -1, 0)), 0.0f, 1e-6f);
}

TEST(Transform, WorldLightsFollowTheCameraEyeLightsDoNot) {
  Scene s;
  s.camera.eye = {0, 0, 10};
  SceneLight world, eye;
  world.light.position = {0, 0, 0, 1};
  world.light.spot_direction = {0, 1, 0};
  eye.space = LightSpace::eye;
  eye.light.position = {1, 2, 3, 1};
  SceneLight off;
  off.light.enabled = false;
  s.lights = {world, eye, off};
  const auto lights = eye_space_lights(s);
  ASSERT_EQ(lights.size(), 2u);
  EXPECT_NEAR(lights[0].position.z, -10.0f, 1e-5f);
  EXPECT_NEAR(lights[0].spot_direction.y, 1.0f, 1e-6f);
  EXPECT_EQ(lights[1].position, Vec4(1, 2, 3, 1));
}

// Axis-aligned rectangles in z = z, drawn with emission only.
std::shared_ptr<const Mesh> rect(float x0, float y0, float x1, float y1, float z = 0.0f) {
  auto m = std::make_shared<Mesh>();
  m->positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  m->normals.assign(4, Vec3(0, 0, 1));
  m->indices = {0, 1, 2, 0, 2, 3};
  return m;
}

Object emissive(std::shared_ptr<const Mesh> mesh, Color c) {
  Object o;
  o.mesh = std::move(mesh);
  o.material.emission = c;
  o.back_material = o.material;
  return o;
}

// A 4x4 image whose window coordinates are world x, y + 2 (orthographic).
Scene pixel_scene() {
  Scene s;
  s.width = s.height = 4;
  s.camera.orthographic_height = 4.0f;
  s.model = IlluminationModel::emissive;
  s.shading = Shading::flat;
  return s;
}

const Color red{1, 0, 0, 1}, green{0, 1, 0, 1};

TEST(Raster, SamplesOnALeftEdgeBelongToTheRightTriangle) {
  Scene s = pixel_scene();
  // Window x = 1.5 is the sample column 1; it lies on the shared edge.
  s.objects = {emissive(rect(-2, -2, -0.5f, 2), red), emissive(rect(-0.5f, -2, 2, 2), green)};
  const Image img = render(s);
  for (int y = 0; y < 4; ++y) {
    EXPECT_EQ(img.pixel(0, y)[0], 255) << y;
    for (int x = 1; x < 4; ++x) EXPECT_EQ(img.pixel(x, y)[1], 255) << x << "," << y;
  }
}

TEST(Raster, SamplesOnABottomEdgeBelongToTheUpperTriangle) {
  Scene s = pixel_scene();
  s.objects = {emissive(rect(-2, -2, 2, -0.5f), red), emissive(rect(-2, -0.5f, 2, 2), green)};
  const Image img = render(s);
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 3; ++y) EXPECT_EQ(img.pixel(x, y)[1], 255) << x << "," << y;  // first row is the top
    EXPECT_EQ(img.pixel(x, 3)[0], 255) << x;
  }
}

// Multisampling: a pixel is the mean of its 4 samples at the standard
// positions (GL window coordinates within the pixel: (0.375, 0.125),
// (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)), rounded to nearest.
TEST(Multisample, APixelIsTheMeanOfItsCoveredSamples) {
  Scene s = pixel_scene();
  s.samples = 4;
  const auto column = [](const Image& img, int x) { return img.pixel(x, 1); };
  // Red up to window x = 1.5: samples 0 and 2 of column 1.
  s.objects = {emissive(rect(-2, -2, -0.5f, 2), red)};
  Image img = render(s);
  for (int y = 0; y < 4; ++y) {
    EXPECT_EQ(img.pixel(0, y)[0], 255) << y;
    EXPECT_EQ(img.pixel(1, y)[0], 128) << y;  // (2 x 255 + 2) / 4
    EXPECT_EQ(img.pixel(2, y)[0], 0) << y;
  }
  // Up to x = 1.875, exactly on sample 1: a right edge does not own it; the
  // green rectangle's left edge does.
  s.objects = {emissive(rect(-2, -2, -0.125f, 2), red), emissive(rect(-0.125f, -2, 2, 2), green)};
  img = render(s);
  EXPECT_EQ(column(img, 1)[0], 191);  // 3 of 4 red
  EXPECT_EQ(column(img, 1)[1], 64);   // 1 of 4 green
  EXPECT_EQ(column(img, 2)[1], 255);
  // Rows: red below window y = 1.625, on sample 2, which the upper (green)
  // rectangle's bottom edge owns. Window row 1 is the image's row 2.
  s.objects = {emissive(rect(-2, -2, 2, -0.375f), red), emissive(rect(-2, -0.375f, 2, 2), green)};
  img = render(s);
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(img.pixel(x, 3)[0], 255) << x;
    EXPECT_EQ(img.pixel(x, 2)[0], 128) << x;
    EXPECT_EQ(img.pixel(x, 2)[1], 128) << x;
    EXPECT_EQ(img.pixel(x, 1)[1], 255) << x;
  }
  // A transparent background: alpha from the coverage.
  s.background = {0, 0, 0, 0};
  s.objects = {emissive(rect(-2, -2, -0.25f, 2), red)};  // to x = 1.75: samples 0, 2, 3
  img = render(s);
  ASSERT_EQ(img.alpha.size(), 16u);
  for (int y = 0; y < 4; ++y) {
    EXPECT_EQ(img.alpha[std::size_t(y) * 4 + 0], 255);
    EXPECT_EQ(img.alpha[std::size_t(y) * 4 + 1], 191);
    EXPECT_EQ(img.alpha[std::size_t(y) * 4 + 2], 0);
  }
  EXPECT_THROW(render(s, {.samples = 2}), InputError);
}

// A pixel whose 4 samples each hold another triangle is the mean of all 4
// colors, each shaded once: vertical strips across column 1 (window x from 1
// to 2), one a sample, at x = 1.125 (sample 2), 1.375 (0), 1.625 (3) and
// 1.875 (1); in every shading, the image's rows alike.
TEST(Multisample, EachOfFourTrianglesInAPixelIsShaded) {
  Scene s = pixel_scene();
  s.samples = 4;
  const Color colors[4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0.2f, 0.6f, 0.8f, 1}};
  const float edges[5] = {-2.0f, -0.75f, -0.5f, -0.25f, 2.0f};
  for (int k = 0; k < 4; ++k) s.objects.push_back(emissive(rect(edges[k], -2, edges[k + 1], 2), colors[k]));
  // Samples 2, 0, 3, 1 of column 1 take strips 0, 1, 2, 3: each strip once.
  const int expected[3] = {(255 + 0 + 0 + 51 + 2) / 4, (0 + 255 + 0 + 153 + 2) / 4, (0 + 0 + 255 + 204 + 2) / 4};
  for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(std::string(to_string(shading)));
    s.shading = shading;
    const Image img = render(s);
    for (int y = 0; y < 4; ++y)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(img.pixel(1, y)[c], expected[c]) << y << " " << c;
    EXPECT_EQ(img.pixel(0, 1)[0], 255);  // strip 0 alone
    EXPECT_EQ(img.pixel(2, 1)[1], 153);  // strip 3 alone
  }
}

// An image whose size is no multiple of the rasterizer's stamps (17 x 14):
// surfaces that run past the viewport are resolved inside it only, and
// every pixel they cover whole is their color, with a transparent
// background's alpha opaque there; in every shading. (Under AddressSanitizer
// this also checks that nothing past the image is touched.)
TEST(Multisample, ImagesOfOddSizesResolveInsideTheViewport) {
  Scene s;
  s.width = 17, s.height = 14;
  s.camera.orthographic_height = 14.0f;
  s.model = IlluminationModel::emissive;
  s.samples = 4;
  s.background = {0, 0, 0, 0};
  // The view spans x in [-8.5, 8.5], y in [-7, 7]: a rectangle from window
  // x = 5 on, past the bottom, its right and top edges cutting the pixels
  // just past the viewport (window x = 18.2, y = 14.3), which stamps draw
  // and the resolve must leave alone; and a strip at window y from 8 to 9.
  s.objects = {emissive(rect(-3.5f, -20.0f, 9.7f, 7.3f), green), emissive(rect(-8.5f, 1.0f, -4.5f, 2.0f), red)};
  for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(std::string(to_string(shading)));
    s.shading = shading;
    const Image img = render(s);
    ASSERT_EQ(img.alpha.size(), 17u * 14u);
    for (int y = 0; y < 14; ++y)
      for (int x = 0; x < 17; ++x) {
        // Image row y is window row 13 - y; a pixel is covered whole or not at all.
        const bool green_here = x >= 5, red_here = x < 4 && 13 - y == 8;
        EXPECT_EQ(img.pixel(x, y)[1], green_here ? 255 : 0) << x << "," << y;
        EXPECT_EQ(img.pixel(x, y)[0], red_here ? 255 : 0) << x << "," << y;
        EXPECT_EQ(img.alpha[std::size_t(y) * 17 + x], green_here || red_here ? 255 : 0) << x << "," << y;
      }
  }
}

// Depth is tested per sample: two rectangles crossing in depth split a pixel
// where they cross, sample by sample.
TEST(Multisample, DepthIsTestedAtEachSample) {
  Scene s = pixel_scene();
  s.samples = 4;
  // Red tilted in depth so that it is nearer than green (z = 0) left of
  // window x = 1.5 and farther right of it; drawn in either order.
  auto tilted = std::make_shared<Mesh>();
  tilted->positions = {{-2, -2, 1.5f}, {2, -2, -2.5f}, {2, 2, -2.5f}, {-2, 2, 1.5f}};
  tilted->normals.assign(4, Vec3(0, 0, 1));
  tilted->indices = {0, 1, 2, 0, 2, 3};
  for (const bool red_first : {true, false}) {
    s.objects = {emissive(tilted, red), emissive(rect(-2, -2, 2, 2), green)};
    if (!red_first) std::swap(s.objects[0], s.objects[1]);
    const Image img = render(s);
    EXPECT_EQ(img.pixel(0, 1)[0], 255);
    EXPECT_EQ(img.pixel(1, 1)[0], 128);  // samples 0 and 2 nearer on red
    EXPECT_EQ(img.pixel(1, 1)[1], 128);
    EXPECT_EQ(img.pixel(2, 1)[1], 255);
  }
}

// Inside a triangle every sample sees it: the pixel is shaded once, at its
// center, so it equals the one-sample render bit for bit. A lit square of
// two triangles filling the view (32 pixels: the rasterizer kernel's
// triangles; 160: too large for it): only pixels along the diagonal the
// triangles share may differ.
TEST(Multisample, InteriorPixelsAreShadedAtTheirCenters) {
  Scene s = pixel_scene();
  s.model = IlluminationModel::phong;
  SceneLight light;
  light.light.position = {0.5f, -0.7f, 1.0f, 1.0f};  // near: the lighting varies across every pixel
  light.light.specular = {1, 1, 1, 1};
  s.lights = {light};
  Object o = emissive(rect(-2, -2, 2, 2), {0, 0, 0, 1});
  o.material.diffuse = {0.6f, 0.5f, 0.4f, 1}, o.material.specular = {0.8f, 0.8f, 0.8f, 1}, o.material.shininess = 20;
  s.objects = {o};
  for (const int size : {32, 160})
    for (Shading shading : {Shading::gouraud, Shading::phong}) {
      SCOPED_TRACE(std::to_string(size) + " " + std::string(to_string(shading)));
      s.width = s.height = size;
      s.shading = shading;
      const Image one = render(s);
      const Image four = render(s, {.samples = 4});
      int varied = 0;
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
          if (std::abs(i - (size - 1 - j)) <= 1) continue;  // the diagonal (image rows are top-down)
          for (int c = 0; c < 3; ++c) ASSERT_EQ(one.pixel(i, j)[c], four.pixel(i, j)[c]) << i << "," << j;
          varied += one.pixel(i, j)[0] != one.pixel(0, 0)[0];
        }
      EXPECT_GT(varied, size * size / 2);  // the lighting does vary
    }
}

// Silhouettes are smoothed; a Renderer that drew with 4 samples draws 1 as a
// fresh one does.
TEST(Multisample, SmoothsEdgesAndLeavesTheRendererAsItWas) {
  Scene scene = default_scene();
  scene.width = 160, scene.height = 120;
  for (Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(to_string(shading));
    scene.shading = shading;
    const Image one = render(scene);
    Renderer r;
    const Image four = r.render(scene, {.samples = 4});
    EXPECT_EQ(r.render(scene, {.samples = 1}).rgb, one.rgb);
    std::size_t edge = 0;
    for (std::size_t p = 0; p < one.rgb.size(); ++p) edge += std::abs(int(one.rgb[p]) - int(four.rgb[p])) > 2;
    EXPECT_GT(edge, 100u);
  }
}

// Vertex colors stand for the ambient and diffuse colors (GL_COLOR_MATERIAL,
// GL_AMBIENT_AND_DIFFUSE): a mesh whose vertices all carry one color renders
// as the same mesh with that color as its material's ambient and diffuse,
// the material's emission and specular kept; a material the object names
// turns them off.
TEST(VertexColors, StandForTheAmbientAndDiffuseColors) {
  Scene scene = default_scene();
  scene.width = 96, scene.height = 72;
  scene.light_model.two_sided = true;
  const Color c{0.9f, 0.4f, 0.1f, 1.0f};
  for (Object& o : scene.objects) {
    auto mesh = std::make_shared<Mesh>(*o.mesh);
    mesh->colors.assign(mesh->positions.size(), Vec3(c.r, c.g, c.b));
    o.mesh = mesh;
  }
  Scene by_material = scene;
  for (Object& o : by_material.objects) {
    o.material.ambient = o.material.diffuse = c;
    o.back_material.ambient = o.back_material.diffuse = c;
  }
  Scene colored = scene;
  for (Object& o : colored.objects) o.color_material = o.back_color_material = {true, true};
  for (Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(to_string(shading));
    const RenderOptions o{.shading = shading};
    const Image want = render(by_material, o);
    EXPECT_EQ(render(colored, o).rgb, want.rgb);
    EXPECT_NE(render(scene, o).rgb, want.rgb);  // not standing for anything: the material's colors
    // Gouraud bit for bit; flat (the mean of three equal colors) and phong
    // (the color interpolated perspective-correctly) within a rounding of it.
    const FloatImage a = render_unclamped(colored, o), b = render_unclamped(by_material, o);
    for (std::size_t i = 0; i < a.rgb.size(); ++i) ASSERT_NEAR(a.rgb[i], b.rgb[i], 1e-6f) << i;
    if (shading == Shading::gouraud) {
      EXPECT_EQ(a.rgb, b.rgb);
    }
  }
  EXPECT_THROW(render(colored, {.color = ColorMode::spectral}), InputError);
  Scene wrong = colored;  // not one color per position: refused, never read past the end
  auto short_colors = std::make_shared<Mesh>(*wrong.objects[0].mesh);
  short_colors->colors.pop_back();
  wrong.objects[0].mesh = short_colors;
  EXPECT_THROW(render(wrong), InputError);
  // A scene file: an object without a material uses them, one with a material does not.
  const auto dir = testing::scratch_dir("glint-colors");
  std::ofstream(dir / "c.obj") << "v -1 -1 0 1 0 0\nv 1 -1 0 1 0 0\nv 1 1 0 1 0 0\nv -1 1 0 1 0 0\nf 1 2 3 4\n";
  std::ofstream(dir / "s.json") << R"({"objects": [{"mesh": "c.obj"}, {"mesh": "c.obj", "material": {}},
      {"mesh": "c.obj", "backMaterial": {}}]})";
  const Scene file = load_scene(dir / "s.json");
  EXPECT_TRUE(file.objects[0].color_material.ambient && file.objects[0].back_color_material.diffuse);
  EXPECT_FALSE(file.objects[1].color_material.any() || file.objects[1].back_color_material.any());
  EXPECT_TRUE(file.objects[2].color_material.any());
  EXPECT_FALSE(file.objects[2].back_color_material.any());
  std::filesystem::remove_all(dir);
}

// In the terms, vertex colors appear in the ambient and diffuse terms only,
// and the terms still add up to the unclamped render.
TEST(VertexColors, AppearInTheirTermsOnly) {
  Scene scene = default_scene();
  scene.width = 64, scene.height = 48;
  for (Object& o : scene.objects) {
    auto mesh = std::make_shared<Mesh>(*o.mesh);
    mesh->colors.resize(mesh->positions.size());
    for (std::size_t v = 0; v < mesh->colors.size(); ++v) mesh->colors[v] = 0.5f + 0.5f * glm::sin(mesh->positions[v]);
    o.mesh = mesh;
    o.color_material = o.back_color_material = {true, true};
  }
  const TermRenders t = render_terms(scene, {.shading = Shading::gouraud});
  const FloatImage all = render_unclamped(scene, {.shading = Shading::gouraud});
  for (std::size_t i = 0; i < all.rgb.size(); ++i) EXPECT_NEAR(t.sum.rgb[i], all.rgb[i], 1e-5f) << i;
}

// sRGB output: bytes by the IEC 61966-2-1 transfer function, from the linear
// color before it is quantized (an emissive color, and the clear color, as
// GL_FRAMEBUFFER_SRGB encodes glClear's too).
TEST(Srgb, BytesAreTheTransferFunctionOfTheLinearColor) {
  const auto formula = [](double c) {
    c = std::clamp(c, 0.0, 1.0);
    const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
    return int(std::floor(s * 255 + 0.5));
  };
  for (int k = 0; k <= 200000; ++k) {
    const float c = float(k) / 200000.0f;
    ASSERT_EQ(srgb_byte(c), formula(c)) << c;
  }
  EXPECT_EQ(srgb_byte(0.5f), 188);
  EXPECT_EQ(srgb_byte(0.0031308f), 10);
  EXPECT_EQ(srgb_byte(-1.0f), 0);
  EXPECT_EQ(srgb_byte(2.0f), 255);
  EXPECT_EQ(srgb_byte(std::nanf("")), 0);
  Scene s = pixel_scene();
  s.background = {0.2f, 0.3f, 0.4f, 1.0f};
  const Color dark{0.002f, 0.25f, 0.7f, 1.0f};
  s.objects = {emissive(rect(-2, -2, 0, 2), dark)};
  for (const int samples : {1, 4}) {
    const Image img = render(s, {.samples = samples, .srgb = true});
    EXPECT_EQ(img.pixel(0, 0)[0], srgb_byte(0.002f));  // 1, where linear bytes give 1 too
    EXPECT_EQ(img.pixel(0, 0)[1], srgb_byte(0.25f));
    EXPECT_EQ(img.pixel(0, 0)[2], srgb_byte(0.7f));
    EXPECT_EQ(img.pixel(3, 0)[0], srgb_byte(0.2f));  // the clear color
    EXPECT_EQ(img.pixel(3, 0)[2], srgb_byte(0.4f));
  }
}

// With 4 samples the terms still add up: the background joins where a
// pixel is partly covered, by its uncovered fraction.
TEST(Multisample, TermsAddUpOnPartlyCoveredPixels) {
  Scene scene = default_scene();
  scene.width = 64, scene.height = 48;
  scene.background = {0.3f, 0.5f, 0.7f, 1.0f};
  const TermRenders t = render_terms(scene, {.samples = 4});
  const FloatImage all = render_unclamped(scene, {.samples = 4});
  int partly = 0;
  for (std::size_t i = 0; i < all.rgb.size(); ++i) {
    EXPECT_NEAR(t.sum.rgb[i], all.rgb[i], 1e-5f) << i;
    partly += t.terms[0].rgb[i] == 0.0f && std::abs(all.rgb[i] - scene.background[int(i % 3)]) > 0.01f;
  }
  EXPECT_GT(partly, 0);
}

TEST(Raster, SharedEdgesLeaveNoGaps) {
  Scene s;
  s.width = 97;
  s.height = 61;
  s.model = IlluminationModel::emissive;
  s.camera.eye = {0.3f, -0.2f, 1.1f};
  s.background = {0, 0, 1, 1};
  // A sphere seen from inside covers the whole view: any gap shows blue.
  Object o = emissive(std::make_shared<Mesh>(make_sphere(3.0f, 37, 23)), red);
  s.objects = {o};
  const Image img = render(s);
  for (std::size_t p = 0; p < img.rgb.size(); p += 3) ASSERT_EQ(img.rgb[p + 2], 0) << p / 3;
}

TEST(Raster, NearerSurfacesWinInAnyOrder) {
  Scene s = pixel_scene();
  s.objects = {emissive(rect(-2, -2, 2, 2, 1.0f), red), emissive(rect(-2, -2, 2, 2, -1.0f), green)};
  EXPECT_EQ(render(s).pixel(1, 1)[0], 255);
  std::swap(s.objects[0], s.objects[1]);
  EXPECT_EQ(render(s).pixel(1, 1)[0], 255);
}

TEST(Raster, TrianglesCrossingTheNearPlaneAreClippedNotDropped) {
  Scene s;
  s.width = s.height = 32;
  s.model = IlluminationModel::emissive;
  s.camera.eye = {0, 0, 1};
  s.camera.near_plane = 0.5f;
  // A floor running from far in front to behind the eye.
  auto m = std::make_shared<Mesh>();
  m->positions = {{-1, -0.3f, 3}, {1, -0.3f, 3}, {0, -0.3f, -20}};
  m->normals.assign(3, Vec3(0, 1, 0));
  m->indices = {0, 1, 2};
  s.objects = {emissive(m, red)};
  const Image img = render(s);
  int covered = 0;
  for (std::size_t p = 0; p < img.rgb.size(); p += 3) covered += img.rgb[p] == 255;
  EXPECT_GT(covered, 50);
}

TEST(Raster, FlatShadingGivesOneColorPerTriangle) {
  Scene s;
  s.width = s.height = 64;
  s.shading = Shading::flat;
  s.model = IlluminationModel::lambert;
  SceneLight l;
  l.light.position = {0.3f, 0.4f, 1, 0};
  s.lights = {l};
  Object o;
  o.mesh = rect(-1, -1, 1, 1);
  o.back_material = o.material;
  s.objects = {o};
  const Image img = render(s);
  // Both triangles of the square have normal +z: the whole square is one color.
  const std::uint8_t* c = img.pixel(32, 32);
  EXPECT_EQ(img.pixel(25, 40)[0], c[0]);
  EXPECT_EQ(img.pixel(40, 25)[0], c[0]);
}

// Where a world point lands in the image, in normalized device coordinates.
Vec3 ndc_of(const Scene& s, Vec3 p, float aspect) {
  const Vec4 c = clip_from_eye(s.camera, aspect) * eye_from_world(s.camera) * Vec4(p, 1.0f);
  return Vec3(c) / c.w;
}

TEST(Framing, EveryViewAndUpAxisFitsTheBoundingBoxTightly) {
  // A box 4 long in x, 1 in y, 2 in z, off the origin.
  auto mesh = std::make_shared<Mesh>(make_cube(1.0f));
  for (Vec3& p : mesh->positions) p = p * Vec3(4, 1, 2) + Vec3(10, -3, 5);
  const std::shared_ptr<const Mesh> box = mesh;
  using View = Framing::View;
  for (const char* up : {"+X", "-X", "+Y", "-Y", "+Z", "-Z"})
    for (View view : {View::iso, View::front, View::back, View::left, View::right, View::top, View::bottom})
      for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f}) {
        SCOPED_TRACE(std::string(up) + " view " + std::to_string(int(view)) + " aspect " + std::to_string(aspect));
        const Framing framing{.up = *axis_from_string(up), .view = view, .aspect = aspect};
        const Scene s = scene_for_model(box, framing);
        float most = 0;
        for (const Vec3& p : box->positions) {
          const Vec3 n = ndc_of(s, p, aspect);
          EXPECT_LE(std::fabs(n.x), 1.0f);
          EXPECT_LE(std::fabs(n.y), 1.0f);
          EXPECT_GT(n.z, -1.0f);  // between the near and far planes
          EXPECT_LT(n.z, 1.0f);
          most = std::max({most, std::fabs(n.x), std::fabs(n.y)});
        }
        EXPECT_GT(most, 0.8f) << "not a tight fit";  // a bounding sphere gives this box about 0.4
        // The model's up axis points up the image (the front, for top and bottom views).
        const Vec3 center(10, -3, 5);
        const Vec3 along = view == View::top      ? -front_of(framing.up)
                           : view == View::bottom ? front_of(framing.up)
                                                  : framing.up;
        EXPECT_GT(ndc_of(s, center + 0.5f * along, aspect).y, ndc_of(s, center, aspect).y);
      }
  EXPECT_FALSE(axis_from_string("+W"));
  EXPECT_FALSE(axis_from_string("xy"));
  EXPECT_FALSE(view_from_string("side"));
}

TEST(Framing, BareModelsWithoutNormalsKeepBoxesBoxes) {
  const auto dir = testing::scratch_dir("glint-framing");
  std::ofstream(dir / "box.obj")
      << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  NormalOptions creased;
  creased.crease_angle = model_crease_angle;
  const Mesh box = load_obj(dir / "box.obj", nullptr, SIZE_MAX, creased);
  // Every face its own four corners, each with the face's normal.
  EXPECT_EQ(box.positions.size(), 24u);
  for (std::size_t t = 0; t < box.triangle_count(); ++t) {
    const Vec3 a = box.positions[box.indices[3 * t]], b = box.positions[box.indices[3 * t + 1]],
               c = box.positions[box.indices[3 * t + 2]];
    const Vec3 face = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::dot(box.normals[box.indices[3 * t + k]], face), 1.0f, 1e-5f);
  }
  // A torus of 24 x 12 faces (15 and 30 degrees apart) stays smooth: one normal a position.
  save_obj(make_torus(1.0f, 0.4f, 24, 12), dir / "sphere.obj");
  std::string text;
  {
    std::ifstream in(dir / "sphere.obj");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("vn", 0) != 0) text += (line.rfind("f ", 0) == 0 ? strip_normals(line) : line) + "\n";
  }
  std::ofstream(dir / "bare.obj") << text;
  const Mesh sphere = load_obj(dir / "bare.obj", nullptr, SIZE_MAX, creased);
  const Mesh smooth = load_obj(dir / "bare.obj");
  EXPECT_EQ(sphere.positions.size(), smooth.positions.size());
  std::filesystem::remove_all(dir);
}

TEST(Render, ATransparentBackgroundGivesAlphaFromCoverage) {
  Scene scene = default_scene();
  scene.width = 160, scene.height = 120;
  const Image opaque = render(scene);
  EXPECT_TRUE(opaque.alpha.empty());
  scene.background = {0.1f, 0.2f, 0.3f, 0.0f};
  for (Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(to_string(shading));
    RenderOptions o;
    o.shading = shading;
    const Image img = render(scene, o);
    ASSERT_EQ(img.alpha.size(), std::size_t(160 * 120));
    // Opaque exactly where the opaque render differs from the clear color.
    Scene drawn = scene;
    drawn.background = {0, 0, 0, 1};
    for (Object& obj : drawn.objects) {
      obj.material = obj.back_material = Material{.emission = {1, 1, 1, 1}};
      obj.run_materials.clear(), obj.run_back_materials.clear();
    }
    drawn.model = IlluminationModel::emissive;
    const Image mask = render(drawn, o);
    std::size_t covered = 0;
    for (std::size_t p = 0; p < img.alpha.size(); ++p) {
      ASSERT_EQ(img.alpha[p], mask.rgb[3 * p] == 255 ? 255 : 0) << p;
      covered += img.alpha[p] == 255;
    }
    EXPECT_GT(covered, 1000u);
    EXPECT_LT(covered, img.alpha.size() - 1000);
    // Written as RGBA and read back the same.
    const auto dir = testing::scratch_dir("glint-alpha");
    write_image(img, dir / "a.png");
    const Image back = read_png(dir / "a.png");
    EXPECT_EQ(back.rgb, img.rgb);
    EXPECT_EQ(back.alpha, img.alpha);
    std::filesystem::remove_all(dir);
  }
  // A half-transparent background: its alpha, rounded as GL rounds.
  scene.background.a = 0.5f;
  const Image half = render(scene);
  EXPECT_EQ(*std::min_element(half.alpha.begin(), half.alpha.end()), 128);
}

TEST(Render, TheNormalsViewShowsNAsRgb) {
  Scene s;
  s.width = s.height = 33;
  s.shading = Shading::normals;
  Object o;
  o.mesh = std::make_shared<Mesh>(make_sphere(1.0f, 64, 32));
  o.back_material = o.material;
  s.objects = {o};
  const Image img = render(s);
  const std::uint8_t* centre = img.pixel(16, 16);  // N = (0, 0, 1) in eye space
  EXPECT_NEAR(centre[0], 128, 2);
  EXPECT_NEAR(centre[1], 128, 2);
  EXPECT_EQ(centre[2], 255);
  EXPECT_GT(img.pixel(16, 8)[1], 160);   // above the centre N leans up: more green
  EXPECT_GT(img.pixel(24, 16)[0], 160);  // to the right: more red
}

TEST(Render, ThreadCountsAndConcurrentRendersAgree) {
  Scene s = default_scene();
  s.width = 200;
  s.height = 150;
  const Image one = render(s, {.threads = 1});
  const Image many = render(s, {.threads = 4});
  EXPECT_EQ(one.rgb, many.rgb);
  Image a, b;
  std::thread ta([&] { a = render(s, {.shading = Shading::gouraud}); });
  std::thread tb([&] { b = render(s, {.shading = Shading::gouraud}); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_NE(a.rgb, one.rgb);
}

// A Renderer keeps its buffers and thread arena from one render to the next:
// whatever came before, each render equals a fresh one.
TEST(Render, AReusedRendererDrawsAsAFreshOne) {
  Scene s = default_scene();
  s.width = 200;
  s.height = 150;
  Renderer renderer;
  for (const int threads : {1, 3, 1, 2})
    for (const Shading shading : {Shading::phong, Shading::gouraud, Shading::flat}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, " + std::string(to_string(shading)));
      const RenderOptions options{.shading = shading, .threads = threads};
      EXPECT_EQ(renderer.render(s, options).rgb, render(s, options).rgb);
    }
}

TEST(Render, RefusesImagesOverTheMemoryLimitBeforeAllocating) {
  Scene s = default_scene();
  try {
    render(s, {.width = 1 << 20, .height = 1 << 20});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos);
  }
  EXPECT_THROW(render(s, {.width = 100, .height = 100, .max_memory = 1000}), InputError);
  EXPECT_NO_THROW(render(s, {.width = 10, .height = 10, .max_memory = framebuffer_bytes(10, 10)}));
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Image, PngRoundTripsAndItsBytesDoNotDependOnTheThreads) {
  const std::filesystem::path dir = testing::scratch_dir("glint-png-test");
  std::mt19937 rng(2);
  // Noise (nothing to compress), flat runs, odd sizes, rows not a multiple of a band, one pixel.
  for (const auto& [width, height, noise] :
       {std::tuple{97, 70, true}, std::tuple{300, 33, false}, std::tuple{1, 1, true}, std::tuple{5, 1000, true}}) {
    Image image;
    image.width = width, image.height = height;
    image.rgb.resize(static_cast<std::size_t>(width) * height * 3);
    for (std::size_t i = 0; i < image.rgb.size(); ++i)
      image.rgb[i] = static_cast<std::uint8_t>(noise ? rng() : (i / 300) % 7 * 30);
    std::string first;
    for (const int threads : {1, 2, 3, 0}) {
      SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height) + " on " + std::to_string(threads));
      const auto path = dir / ("t" + std::to_string(threads) + ".png");
      write_image(image, path, threads);
      const Image back = read_png(path);
      EXPECT_EQ(back.width, width);
      EXPECT_EQ(back.height, height);
      EXPECT_EQ(back.rgb, image.rgb);
      const std::string bytes = file_bytes(path);
      if (first.empty()) first = bytes;
      EXPECT_EQ(bytes, first);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace glint
