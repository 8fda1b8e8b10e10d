// OBJ loading, its errors, and generated meshes with known normals.
#include "glint/mesh.hpp"
#include "util/huge_pages.hpp"
#include "util/threads.hpp"

#include "scratch.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <variant>

namespace glint {
namespace {

using Vec2 = glm::vec2;

class Obj : public ::testing::Test {
 protected:
  std::filesystem::path dir = testing::scratch_dir("glint-mesh-test");
  void TearDown() override { std::filesystem::remove_all(dir); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
  std::string error_of(const std::string& text) {
    try {
      load_obj(write("bad.obj", text));
    } catch (const InputError& e) {
      return e.describe();
    }
    return "no error";
  }
};

TEST_F(Obj, UsesVnNormals) {
  const Mesh m = load_obj(write("a.obj",
                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nvn 0 1 0\n"
                                "f 1//1 2//1 3//2\n"));
  ASSERT_EQ(m.triangle_count(), 1u);
  EXPECT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));  // renormalized
  EXPECT_EQ(m.normals[2], Vec3(0, 1, 0));
}

TEST_F(Obj, ComputesSmoothNormalsWhenAbsent) {
  // Two triangles of a unit square in z = 0, one of them wound clockwise away:
  // all normals are +z for a consistently wound square.
  const Mesh m = load_obj(write("b.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  ASSERT_EQ(m.triangle_count(), 2u);  // the quad is triangulated
  for (const Vec3& n : m.normals) EXPECT_NEAR(glm::distance(n, Vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST_F(Obj, SmoothNormalsAreAreaWeighted) {
  // A roof: a big face with normal +z and a small one with normal +x share vertex 1.
  Mesh m;
  m.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -1}, {0, 1, 0}};
  m.indices = {0, 1, 2, 0, 4, 3};
  compute_smooth_normals(m);
  const Vec3 expected = glm::normalize(Vec3(-1.0f, 0.0f, 16.0f));  // areas 8 and 0.5
  EXPECT_NEAR(glm::distance(m.normals[0], expected), 0.0f, 1e-6f);
  // Angle-weighted: both faces meet vertex 0 at 90 degrees, so they count alike.
  Mesh a = m;
  compute_normals(a, {.weighting = NormalOptions::Weighting::angle});
  EXPECT_NEAR(glm::distance(a.normals[a.indices[0]], glm::normalize(Vec3(-1.0f, 0.0f, 1.0f))), 0.0f, 1e-6f);
}

// A unit cube with shared corners and no normals, as many OBJ files have it.
const char* cube_obj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

TEST_F(Obj, NormalOptionsCreaseAndFacet) {
  // Area weighting leans towards the faces whose two triangles both meet a
  // corner; angle weighting counts each face's 90 degrees: the diagonal.
  const Mesh smooth = load_obj(write("c1.obj", cube_obj));
  EXPECT_EQ(smooth.positions.size(), 8u);
  const Mesh angled =
      load_obj(write("c0.obj", cube_obj), nullptr, SIZE_MAX, {.weighting = NormalOptions::Weighting::angle});
  ASSERT_EQ(angled.positions.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_GT(glm::dot(smooth.normals[i], glm::normalize(smooth.positions[i] - Vec3(0.5f))), 0.9f);
    EXPECT_NEAR(glm::dot(angled.normals[i], glm::normalize(angled.positions[i] - Vec3(0.5f))), 1.0f, 1e-5f);
  }
  const Mesh creased = load_obj(write("c2.obj", cube_obj), nullptr, SIZE_MAX, {.crease_angle = 30.0f});
  EXPECT_EQ(creased.positions.size(), 24u);
  for (const Vec3& n : creased.normals)
    EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0f, 1e-6f);
  const Mesh faceted = load_obj(write("c3.obj", cube_obj), nullptr, SIZE_MAX, {.faceted = true});
  EXPECT_EQ(faceted.positions.size(), 24u);
}

TEST_F(Obj, SmoothingGroupsAreHonoured) {
  EXPECT_EQ(load_obj(write("g1.obj", std::string("s off\n") + cube_obj)).positions.size(), 24u);
  EXPECT_EQ(load_obj(write("g2.obj", std::string("s 1\n") + cube_obj)).positions.size(), 8u);
  // Two groups: the top face smooth on its own, the rest smooth together.
  const std::string two = std::string(cube_obj).insert(std::string(cube_obj).find("f 5 6 7 8"), "s 2\n");
  const Mesh m = load_obj(
      write("g3.obj", "s 1\n" + two.substr(0, two.find("f 1 2 6 5")) + "s 1\n" + two.substr(two.find("f 1 2 6 5"))));
  EXPECT_EQ(m.positions.size(), 12u);  // the top's 4 corners apart from the other 8
  EXPECT_NE(error_of("v 0 0 0\ns smooth\n").find("is not a smoothing group"), std::string::npos);
}

TEST_F(Obj, UsesTheMtlMaterial) {
  write("c.mtl", "newmtl shiny\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.8 0.9\nNs 77\n");
  const Mesh m = load_obj(write("c.obj", "mtllib c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n"));
  ASSERT_TRUE(m.material);
  EXPECT_EQ(m.material->ambient, Color(0.1f, 0.2f, 0.3f, 1.0f));
  EXPECT_EQ(m.material->specular, Color(0.7f, 0.8f, 0.9f, 1.0f));
  EXPECT_EQ(m.material->shininess, 77.0f);
}

TEST_F(Obj, ErrorsNameFileAndLine) {
  EXPECT_NE(error_of("v 0 0 0\nv 1 x 0\n").find("bad.obj:2:5: 'x' is not a number"), std::string::npos)
      << error_of("v 0 0 0\nv 1 x 0\n");
  EXPECT_NE(error_of("v 0 0\n").find("bad.obj:1:1: 'v' needs 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").find("bad.obj:4:7: vertex index 4 is out of range"),
            std::string::npos)
      << error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2 3\n").find("normal index 1 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n").find("bad.obj:3:1: a face needs at least 3 vertices"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a\n").find("is not a face vertex"), std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").find("vertex index 0 is out of range"), std::string::npos);
  try {
    load_obj(dir / "missing.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.describe().find("missing.obj: cannot open file"), std::string::npos);
  }
}

// A polygon's corners as one OBJ face.
std::string polygon_obj(const std::vector<Vec3>& corners) {
  std::string text, face = "f";
  for (std::size_t i = 0; i < corners.size(); ++i) {
    text += "v " + std::to_string(corners[i].x) + " " + std::to_string(corners[i].y) + " " +
            std::to_string(corners[i].z) + "\n";
    face += " " + std::to_string(i + 1);
  }
  return text + face + "\n";
}

// Twice the signed area of a triangle in the xy plane.
float area2(Vec3 a, Vec3 b, Vec3 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

bool inside_polygon(const std::vector<Vec3>& poly, Vec3 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

TEST_F(Obj, ConcaveFacesAreCutByEarClippingInTheirPlane) {
  std::vector<std::pair<std::string, std::vector<Vec3>>> shapes;
  // A ring with a notch cut out of it (a C): the outer arc, then the inner one back.
  std::vector<Vec3> ring;
  for (int k = 0; k <= 20; ++k) {
    const float a = 0.4f + 5.5f * float(k) / 20.0f;
    ring.emplace_back(2.0f * std::cos(a), 2.0f * std::sin(a), 0.0f);
  }
  for (int k = 20; k >= 0; --k) {
    const float a = 0.4f + 5.5f * float(k) / 20.0f;
    ring.emplace_back(1.2f * std::cos(a), 1.2f * std::sin(a), 0.0f);
  }
  shapes.emplace_back("ring", ring);
  shapes.emplace_back("L", std::vector<Vec3>{{0, 0, 0}, {3, 0, 0}, {3, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}});
  std::vector<Vec3> star, bent_star;
  for (int k = 0; k < 10; ++k) {
    const float a = float(k) * std::numbers::pi_v<float> / 5.0f, r = k % 2 ? 0.8f : 2.0f;
    star.emplace_back(r * std::cos(a), r * std::sin(a), 0.0f);
    bent_star.emplace_back(r * std::cos(a), r * std::sin(a), k % 3 == 0 ? 0.15f : -0.1f);  // not planar
  }
  shapes.emplace_back("star", star);
  shapes.emplace_back("bent star", bent_star);
  for (const auto& [name, poly] : shapes) {
    SCOPED_TRACE(name);
    const Mesh m = load_obj(write("p.obj", polygon_obj(poly)));
    ASSERT_EQ(m.triangle_count(), poly.size() - 2);
    float polygon_area = 0, triangles_area = 0;
    for (std::size_t i = 0; i < poly.size(); ++i)
      polygon_area += area2({0, 0, 0}, poly[i], poly[(i + 1) % poly.size()]);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                 c = m.positions[m.indices[3 * t + 2]];
      const float twice = area2(a, b, c);
      EXPECT_GE(twice, 0.0f) << "triangle " << t << " winds against the face";
      triangles_area += std::fabs(twice);
      EXPECT_TRUE(inside_polygon(poly, (a + b + c) / 3.0f)) << "triangle " << t << " lies outside the face";
    }
    // Covering the face once: no triangle outside it, none over another.
    EXPECT_NEAR(triangles_area, polygon_area, 1e-3f * polygon_area);
  }
  // Convex faces keep the fan around their first corner.
  std::vector<Vec3> pentagon;
  for (int k = 0; k < 5; ++k) pentagon.emplace_back(std::cos(float(k) * 1.2566f), std::sin(float(k) * 1.2566f), 0.0f);
  const Mesh m = load_obj(write("c.obj", polygon_obj(pentagon)));
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST_F(Obj, EachUsemtlRunHasItsMaterialAndItsOwnVertices) {
  std::ofstream(dir / "m.mtl") << "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\nKs 0.5 0.5 0.5\nNs 20\n";
  // A strip of four quads sharing edges: red, blue, red again, then a name no library has.
  std::string text = "mtllib m.mtl\nusemtl blue\n";
  for (int i = 0; i <= 4; ++i) text += "v " + std::to_string(i) + " 0 0\nv " + std::to_string(i) + " 1 0\n";
  const auto quad = [](int i) {
    return "f " + std::to_string(2 * i + 1) + " " + std::to_string(2 * i + 3) + " " + std::to_string(2 * i + 4) + " " +
           std::to_string(2 * i + 2) + "\n";
  };
  text += "usemtl red\n" + quad(0) + "usemtl red\nusemtl blue\n" + quad(1) + "usemtl red\n" + quad(2) +
          "usemtl nowhere\n" + quad(3) + "usemtl blue\n";
  Warnings warnings;
  const Mesh m = load_obj(write("runs.obj", text), &warnings);
  ASSERT_EQ(m.runs.size(), 4u);  // the usemtl before any face and the one after the last start no run
  EXPECT_EQ(m.runs[0].name, "red");
  EXPECT_EQ(m.runs[1].name, "blue");
  EXPECT_EQ(m.runs[2].name, "red");
  EXPECT_EQ(m.runs[3].name, "nowhere");
  ASSERT_TRUE(m.runs[0].material && m.runs[1].material && m.runs[2].material);
  EXPECT_EQ(m.runs[0].material->diffuse, Color(1, 0, 0, 1));
  EXPECT_EQ(m.runs[1].material->diffuse, Color(0, 0, 1, 1));
  EXPECT_EQ(m.runs[1].material->shininess, 20.0f);
  EXPECT_FALSE(m.runs[3].material.has_value());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("material 'nowhere' is not in its material libraries"), std::string::npos);
  EXPECT_EQ(m.material->diffuse, Color(1, 0, 0, 1));  // the first used, as before
  // Each run's triangles in file order, using only the run's own vertices:
  // copies where runs share an edge, as each draw call lights its own.
  ASSERT_EQ(m.triangle_count(), 8u);
  for (std::size_t r = 0; r < m.runs.size(); ++r) {
    EXPECT_EQ(m.runs[r].first_triangle, 2 * r);
    const std::size_t lo = m.runs[r].first_vertex,
                      hi = r + 1 < m.runs.size() ? m.runs[r + 1].first_vertex : m.positions.size();
    EXPECT_EQ(hi - lo, 4u);
    for (std::size_t c = 6 * r; c < 6 * r + 6; ++c) {
      EXPECT_GE(m.indices[c], lo);
      EXPECT_LT(m.indices[c], hi);
    }
    EXPECT_EQ(m.positions[m.indices[6 * r]], Vec3(float(r), 0, 0));
  }
  EXPECT_EQ(m.normals.size(), m.positions.size());
  // One material throughout: no runs, nothing copied.
  const Mesh one = load_obj(write("one.obj", "mtllib m.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_TRUE(one.runs.empty());
  EXPECT_EQ(one.positions.size(), 3u);
}

TEST_F(Obj, LenientWhereRealFilesNeedItStrictWhereBroken) {
  // A bare `s` changes nothing (as tinyobjloader and assimp read it).
  Warnings warnings;
  const Mesh bare = load_obj(write("s.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\ns\nf 1 2 3\n"), &warnings);
  EXPECT_EQ(bare.triangle_count(), 1u);
  EXPECT_TRUE(warnings.empty());
  // `usemtl` with no name: the default material, with a warning.
  std::ofstream(dir / "m.mtl") << "newmtl red\nKd 1 0 0\n";
  const Mesh none = load_obj(write("u.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl\nf 1 2 3\n"), &warnings);
  EXPECT_FALSE(none.material.has_value());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("u.obj: line 5: 'usemtl' without a name; the faces after it get the default material"),
            std::string::npos)
      << warnings[0];
  // UTF-8's byte order mark is skipped.
  EXPECT_EQ(load_obj(write("b.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).triangle_count(), 1u);
  // Nothing to draw, or no text at all: errors naming the file and why.
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\n").find("bad.obj: nothing to draw: the OBJ file has no faces"),
            std::string::npos);
  EXPECT_NE(error_of("v 0 0 0\nv 1 0 0\nl 1 2\np 1\n").find("no faces, only lines and points (2 l and p statements)"),
            std::string::npos);
  EXPECT_NE(error_of("").find("nothing to draw"), std::string::npos);
  EXPECT_NE(error_of(std::string("\xFF\xFEv\0 \0", 6)).find("bad.obj: the file is UTF-16 (little-endian) text"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("\xFE\xFF\0v", 4)).find("UTF-16 (big-endian)"), std::string::npos);
  EXPECT_NE(error_of(std::string("\xFF\xFE\0\0v\0\0\0", 8)).find("UTF-32 (little-endian)"), std::string::npos);
  EXPECT_NE(
      error_of(std::string("v 0 0 0\nv 1 \0 0\n", 17)).find("bad.obj:2:5: a NUL byte: this is not a text OBJ file"),
      std::string::npos)
      << error_of(std::string("v 0 0 0\nv 1 \0 0\n", 17));
}

// `v x y z r g b` gives a vertex color, as tinyobjloader and assimp read it;
// `v x y z w` none; vertices without one are white once any has one. The
// colors follow their vertices wherever vertices are copied (normals split
// at creases, usemtl runs, v//vn pairs).
TEST_F(Obj, VertexColorsFollowTheirVertices) {
  Mesh m = load_obj(write("c.obj", "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0.5 1\nv 1 1 0 1\nf 1 2 3\nf 2 4 3\n"));
  ASSERT_EQ(m.colors.size(), m.positions.size());
  EXPECT_EQ(m.colors[0], Vec3(1, 0, 0));
  EXPECT_EQ(m.colors[1], Vec3(1, 1, 1));
  EXPECT_EQ(m.colors[2], Vec3(0, 0.5f, 1));
  EXPECT_EQ(m.colors[3], Vec3(1, 1, 1));  // w, not a color
  EXPECT_TRUE(load_obj(write("w.obj", "v 0 0 0 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).colors.empty());
  // A cube's corners, colored by position, faceted: every copy keeps its color.
  std::string cube;
  for (int k = 0; k < 8; ++k)
    cube += "v " + std::to_string(k & 1) + " " + std::to_string(k >> 1 & 1) + " " + std::to_string(k >> 2) + " " +
            std::to_string(k & 1) + " " + std::to_string(k >> 1 & 1) + " " + std::to_string(k >> 2) + "\n";
  cube += "mtllib m.mtl\nusemtl a\nf 1 3 4 2\nf 5 6 8 7\nusemtl b\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  write("m.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
  NormalOptions faceted;
  faceted.faceted = true;
  m = load_obj(write("cube.obj", cube), nullptr, SIZE_MAX, faceted);
  EXPECT_EQ(m.runs.size(), 2u);
  EXPECT_EQ(m.positions.size(), 24u);
  ASSERT_EQ(m.colors.size(), m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) EXPECT_EQ(m.colors[v], m.positions[v]) << v;
  std::string paired;
  for (int k = 0; k < 3; ++k) paired += "v " + std::to_string(k) + " 0 " + std::to_string(k % 2) + " 0.25 0.5 0.75\n";
  paired += "vn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//1\nf 1//2 3//2 2//2\n";
  m = load_obj(write("p.obj", paired));
  ASSERT_EQ(m.colors.size(), 6u);
  for (const Vec3& c : m.colors) EXPECT_EQ(c, Vec3(0.25f, 0.5f, 0.75f));
  // Written and read back.
  save_obj(m, dir / "saved.obj");
  EXPECT_EQ(load_obj(dir / "saved.obj").colors, m.colors);
}

TEST_F(Obj, NonFiniteNumbersAreCountedInAWarning) {
  Warnings warnings;
  const Mesh m = load_obj(write("n.obj", "v 0 0 0\nv 1 0 0\nv nan 1 inf\nv 0 -inf 0\nf 1 2 3\nf 1 2 4\n"), &warnings);
  EXPECT_EQ(m.triangle_count(), 2u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("3 NaN or infinite numbers"), std::string::npos) << warnings[0];
}

TEST_F(Obj, NegativeIndicesAreRelative) {
  const Mesh m = load_obj(write("d.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"));
  EXPECT_EQ(m.triangle_count(), 1u);
}

TEST_F(Obj, SaveThenLoadKeepsTheMesh) {
  const Mesh t = make_torus(1.0f, 0.25f, 12, 8);
  save_obj(t, dir / "t.obj");
  const Mesh u = load_obj(dir / "t.obj");
  EXPECT_EQ(u.triangle_count(), t.triangle_count());
}

// A file large enough to be parsed in parts on several threads: a grid of
// vertices, normals and texture coordinates, faces written by `face` (from
// the three corners' vertex numbers), and `late` inserted at about each
// fraction of the faces given.
std::string grid_obj(const std::function<std::string(int, int, int)>& face,
                     const std::vector<std::pair<double, std::string>>& late = {}) {
  constexpr int n = 150;
  std::string text = "# a grid\no grid\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = float(i) / n, y = float(j) / n;
      text += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(x * y) + "\n";
      text += "vn " + std::to_string(-y) + " " + std::to_string(-x) + " 1\n";
      text += "vt " + std::to_string(x) + " " + std::to_string(y) + "\n";
    }
  const int faces = 2 * (n - 1) * (n - 1);
  std::size_t next = 0;
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i)
      for (int half = 0; half < 2; ++half, ++f) {
        while (next < late.size() && f >= late[next].first * faces) text += late[next++].second + "\n";
        const int a = j * n + i + 1, b = a + 1, c = a + n, d = c + 1;
        text += half ? face(b, d, c) : face(a, b, c);
        text += "\n";
      }
  for (; next < late.size(); ++next) text += late[next].second + "\n";
  return text;
}

TEST_F(Obj, PartsParsedAheadGiveWhatOneThreadGives) {
  const auto paired = [](int a, int b, int c) {
    return "f " + std::to_string(a) + "//" + std::to_string(a) + " " + std::to_string(b) + "//" + std::to_string(b) +
           " " + std::to_string(c) + "//" + std::to_string(c);
  };
  const auto plain = [](int a, int b, int c) {
    return "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c);
  };
  const auto textured = [](int a, int b, int c) {
    std::string out = "f";
    for (const int v : {a, b, c}) out += " " + std::to_string(v) + "/" + std::to_string(v) + "/" + std::to_string(v);
    return out;
  };
  std::ofstream(dir / "m.mtl") << "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"paired", grid_obj(paired)},
      {"plain", grid_obj(plain)},
      {"textured", grid_obj(textured, {{0.6, "f 1/1/1 2/2/2 3/3/3 151/151/151"}})},  // and a quad
      {"unpaired late", grid_obj(paired, {{0.8, "f 1//2 2//3 3//1"}})},
      {"no normals late", grid_obj(paired, {{0.7, "f 1 2 3"}})},
      {"groups late", grid_obj(plain, {{0.4, "s 1"}, {0.9, "s off"}})},
      {"material late", grid_obj(plain, {{0.1, "mtllib m.mtl"}, {0.75, "usemtl red"}})},
      {"material runs",
       grid_obj(
           plain,
           {{0.1, "mtllib m.mtl"}, {0.2, "usemtl red"}, {0.5, "usemtl blue"}, {0.55, "usemtl red"}, {0.9, "usemtl"}})},
      {"negative late", grid_obj(plain, {{0.85, "f -1 -2 -3"}})},
      {"vertex colors late", grid_obj(plain, {{0.5, "v 0.5 0.5 0 1 0 0"}, {0.9, "v 0.2 0.2 0 0 1 0.5\nf -1 -2 -3"}})},
      {"comments and names", grid_obj(plain, {{0.3, "g part # named"}, {0.6, "   # indented"}, {0.9, "l 1 2"}})},
      {"non-finite late", grid_obj(plain, {{0.8, "v nan 0 inf"}})},
      {"index past the end late", grid_obj(plain, {{0.9, "f 1 2 999999"}})},
      {"forward reference late", grid_obj(plain, {{0.95, "f 1 2 22502"}, {0.96, "v 0 0 0\nv 0 0 1\nv 1 0 0"}})},
      {"texture index past the end", grid_obj(textured, {{0.7, "f 1/1/1 2/99999/2 3/3/3"}})},
      {"bad number late", grid_obj(plain, {{0.9, "v 1 2 x"}})},
      {"two errors", grid_obj(plain, {{0.3, "f 1 2"}, {0.9, "v 1 2 x"}})},
      {"zero index late", grid_obj(plain, {{0.8, "f 0 1 2"}})},
      {"concave late", grid_obj(plain, {{0.6, "f 1 3 2 152 151"}, {0.8, "f -1 -4 -2 -3"}})},
      {"bare s and nameless usemtl late", grid_obj(plain, {{0.5, "s"}, {0.7, "usemtl"}})},
      {"nul late", grid_obj(plain, {{0.9, std::string("v 1 2\0", 6)}})},
      {"crlf",
       [&] {
         std::string text = grid_obj(paired), out;
         for (const char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
         return out;
       }()},
      {"no final newline",
       [&] {
         std::string text = grid_obj(plain);
         text.pop_back();
         return text;
       }()},
  };
  const auto load = [&](const std::filesystem::path& path, int threads,
                        Warnings& warnings) -> std::variant<Mesh, std::string> {
    Arena arena(threads);
    std::variant<Mesh, std::string> out;
    arena.execute([&] {
      try {
        out = load_obj(path, &warnings);
      } catch (const InputError& e) {
        out = e.describe();
      }
    });
    return out;
  };
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    const std::filesystem::path path = write(name + ".obj", text);
    ASSERT_GT(text.size(), std::size_t{4} << 18);  // room for four parts
    Warnings one_warnings;
    const auto one = load(path, 1, one_warnings);
    for (const int threads : {2, 3, 4}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      Warnings warnings;
      const auto many = load(path, threads, warnings);
      ASSERT_EQ(many.index(), one.index());
      EXPECT_EQ(warnings, one_warnings);
      if (const auto* error = std::get_if<std::string>(&one)) {
        EXPECT_EQ(std::get<std::string>(many), *error);
        continue;
      }
      const Mesh& a = std::get<Mesh>(one);
      const Mesh& b = std::get<Mesh>(many);
      EXPECT_EQ(a.indices, b.indices);
      ASSERT_EQ(a.positions.size(), b.positions.size());
      ASSERT_EQ(a.normals.size(), b.normals.size());
      EXPECT_EQ(0, std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)));
      EXPECT_EQ(0, std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3)));
      EXPECT_EQ(a.colors, b.colors);
      EXPECT_EQ(a.material.has_value(), b.material.has_value());
      ASSERT_EQ(a.runs.size(), b.runs.size());
      for (std::size_t r = 0; r < a.runs.size(); ++r) {
        EXPECT_EQ(a.runs[r].first_triangle, b.runs[r].first_triangle);
        EXPECT_EQ(a.runs[r].first_vertex, b.runs[r].first_vertex);
        EXPECT_EQ(a.runs[r].name, b.runs[r].name);
      }
    }
  }
  // Where they are errors, the errors name the line in question.
  EXPECT_NE(std::get<std::string>([&] {
              Warnings w;
              return load(write("e.obj", grid_obj(plain, {{0.9, "v 1 2 x"}})), 4, w);
            }())
                .find("'x' is not a number"),
            std::string::npos);
}

// The loader's memory helpers: room past a vector's elements given back (its
// pages read as zeros again where the platform gives memory back, the
// elements kept); growth without zeros.
TEST(LargeBuffers, UnusedRoomIsGivenBackAndTheElementsKept) {
  std::vector<std::uint8_t> v;
  v.reserve(std::size_t{64} << 12);  // 64 pages
  v.resize(v.capacity(), 0xAB);
  v.resize(5000);  // the elements end inside the second page
  release_unused(v);
  for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(v[i], 0xAB) << i;
  const std::uint8_t* room = v.data();
  const auto first_free = (reinterpret_cast<std::uintptr_t>(room) + v.size() + 4095) & ~std::uintptr_t{4095};
  const std::size_t from = first_free - reinterpret_cast<std::uintptr_t>(room);
  const std::size_t to = ((reinterpret_cast<std::uintptr_t>(room) + v.capacity()) & ~std::uintptr_t{4095}) -
                         reinterpret_cast<std::uintptr_t>(room);
  ASSERT_LT(from, to);
  const int released = platform::releases_pages() ? 0 : 0xAB;
  for (std::size_t i = from; i < to; i += 512) ASSERT_EQ(room[i], released) << i;  // given back: zeros
  for (std::size_t i = v.size(); i < from; ++i) ASSERT_EQ(room[i], 0xAB) << i;  // the page still in use: kept
}

TEST(LargeBuffers, UninitializedVectorsGrowWithoutZeros) {
  uninitialized_vector<std::uint32_t> v;
  v.reserve(1000);
  v.resize(1000);
  std::fill(v.begin(), v.end(), 7u);
  v.resize(10);
  v.resize(1000);  // no zeros written over the room
  EXPECT_EQ(v[999], 7u);
  v.resize(2000, 3u);  // a value given is written
  EXPECT_EQ(v[1500], 3u);
}

TEST(Generated, SphereNormalsAreRadial) {
  const Mesh s = make_sphere(2.0f, 16, 8);
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(s.positions[i]), 2.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(s.normals[i], s.positions[i] / 2.0f), 0.0f, 1e-5f);
  }
}

TEST(Generated, CylinderAndConeNormalsAreAnalytic) {
  const Mesh c = make_cylinder(2.0f, 3.0f, 12, true);
  for (std::size_t i = 0; i < c.positions.size(); ++i) {
    const Vec3 p = c.positions[i], n = c.normals[i];
    if (n.z == 0.0f) {  // the side: radial
      EXPECT_NEAR(glm::distance(n, Vec3(p.x, p.y, 0) / 2.0f), 0.0f, 1e-5f);
    } else {  // the caps: along the axis, away from the middle
      EXPECT_EQ(std::abs(n.z), 1.0f);
      EXPECT_GT(n.z * p.z, 0.0f);
    }
  }
  // A cone of radius 1, height 2: the side's normal is (2 cos u, 2 sin u, 1) / sqrt(5).
  const Mesh k = make_cone(1.0f, 2.0f, 16, false);
  for (std::size_t i = 0; i < k.positions.size(); ++i) {
    const float u = std::atan2(k.positions[i].y, k.positions[i].x);
    if (glm::length(Vec2(k.positions[i])) < 1e-6f) continue;  // the apex ring: checked by winding below
    EXPECT_NEAR(glm::distance(k.normals[i], Vec3(2 * std::cos(u), 2 * std::sin(u), 1) / std::sqrt(5.0f)), 0.0f, 1e-5f);
  }
}

TEST(Generated, CubeAndPlane) {
  const Mesh cube = make_cube(2.0f);
  EXPECT_EQ(cube.positions.size(), 24u);
  for (std::size_t i = 0; i < cube.positions.size(); ++i)
    EXPECT_NEAR(glm::dot(cube.positions[i], cube.normals[i]), 1.0f, 1e-6f);  // each face at distance 1
  const Mesh plane = make_plane(4.0f, 3);
  EXPECT_EQ(plane.positions.size(), 16u);
  EXPECT_EQ(plane.positions.front(), Vec3(-2, -2, 0));
  EXPECT_EQ(plane.positions.back(), Vec3(2, 2, 0));
}

TEST(Generated, WindingAgreesWithNormals) {
  for (const Mesh& m : {make_sphere(1.0f, 16, 8), make_torus(1.0f, 0.3f, 16, 8), make_cube(1.0f), make_plane(1.0f, 4),
                        make_cylinder(1.0f, 2.0f, 9, true), make_cone(1.0f, 2.0f, 9, true)})
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const auto a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
      const Vec3 face = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
      if (glm::length(face) < 1e-7f) continue;  // the sphere's pole triangles are degenerate
      EXPECT_GT(glm::dot(face, m.normals[a] + m.normals[b] + m.normals[c]), 0.0f);
    }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Positions welded within 1e-5: every edge of a closed surface then borders
// exactly two non-degenerate triangles.
bool watertight(const Mesh& m) {
  std::vector<std::uint32_t> id(m.positions.size());
  std::vector<Vec3> unique;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    std::size_t k = 0;
    while (k < unique.size() && glm::distance(unique[k], m.positions[i]) > 1e-5f) ++k;
    if (k == unique.size()) unique.push_back(m.positions[i]);
    id[i] = static_cast<std::uint32_t>(k);
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t v[3] = {id[m.indices[3 * t]], id[m.indices[3 * t + 1]], id[m.indices[3 * t + 2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(v[k], v[(k + 1) % 3])];
  }
  for (const auto& [edge, count] : edges)
    if (count != 2) return false;
  return !edges.empty();
}

Profile semicircle(int n) {
  Profile p;
  for (int i = 0; i <= n; ++i) {
    const float t = std::numbers::pi_v<float> * float(i) / float(n);
    p.points.emplace_back(std::sin(t), -std::cos(t));
  }
  p.points.front().x = p.points.back().x = 0.0f;
  return p;
}

TEST(Revolve, ASemicircleGivesTheSpheresNormals) {
  const Mesh m = make_revolve(semicircle(24), 32);
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    EXPECT_NEAR(glm::distance(m.normals[i], glm::normalize(m.positions[i])), 0.0f, 1e-5f) << i;
  EXPECT_TRUE(watertight(m));
}

TEST(Revolve, ALineGivesTheConesNormals) {
  Profile p;
  p.points = {{1.0f, 0.0f}, {0.0f, 2.0f}};
  const Mesh m = make_revolve(p, 16);
  const Mesh cone = make_cone(1.0f, 2.0f, 16, false);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (m.positions[i].z > 1.99f) {  // the apex, a pole: along the axis
      EXPECT_EQ(m.normals[i], Vec3(0, 0, 1));
      continue;
    }
    const float u = std::atan2(m.positions[i].y, m.positions[i].x);
    EXPECT_NEAR(glm::distance(m.normals[i], Vec3(2 * std::cos(u), 2 * std::sin(u), 1) / std::sqrt(5.0f)), 0.0f, 1e-5f);
  }
  (void)cone;
}

TEST(Revolve, NormalsAgreeWithFiniteDifferencesOfTheSurface) {
  for (auto curve : {Profile::Curve::bezier, Profile::Curve::bspline}) {
    Profile p;
    p.curve = curve;
    p.samples = 64;
    p.points = {{0.5f, -1.0f}, {1.5f, -0.5f}, {0.3f, 0.3f}, {0.8f, 1.2f}};  // a vase
    const int segments = 128;
    const Mesh m = make_revolve(p, segments);
    const int cols = segments + 1;
    const int rows = static_cast<int>(m.positions.size()) / cols;
    for (int i = 1; i + 1 < rows; ++i)
      for (int j = 1; j < segments; ++j) {
        const Vec3 dt = m.positions[(i + 1) * cols + j] - m.positions[(i - 1) * cols + j];
        const Vec3 dth = m.positions[i * cols + j + 1] - m.positions[i * cols + j - 1];
        const Vec3 fd = glm::normalize(glm::cross(dth, dt));
        EXPECT_GT(glm::dot(fd, m.normals[i * cols + j]), 0.999f) << int(curve) << " " << i << "," << j;
      }
  }
}

TEST(Revolve, AClosedProfileIsWatertightAndCornersAreCreased) {
  Profile circle;  // a torus from a closed polyline
  for (int i = 0; i <= 16; ++i) {
    const float t = 2 * std::numbers::pi_v<float> * float(i % 16) / 16.0f;
    circle.points.emplace_back(2.0f + 0.5f * std::cos(t), 0.5f * std::sin(t));
  }
  EXPECT_TRUE(watertight(make_revolve(circle, 24)));
  // A cylinder with caps from a polyline: its corners are split, so the side
  // normals are horizontal and the cap normals vertical.
  Profile can;
  can.points = {{0, -1}, {1, -1}, {1, 1}, {0, 1}};
  const Mesh m = make_revolve(can, 12);
  EXPECT_TRUE(watertight(m));
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const Vec3 n = m.normals[i];
    EXPECT_TRUE(std::abs(n.z) == 1.0f || std::abs(n.z) < 1e-6f) << i;
  }
  // Partial sweeps are open.
  EXPECT_FALSE(watertight(make_revolve(can, 6, 180.0f)));
  Profile too_short;
  too_short.points = {{1, 0}};
  EXPECT_THROW(make_revolve(too_short, 8), std::invalid_argument);
}


TEST(Teapot, HasNewellsProportions) {
  const Mesh m = make_teapot(12);
  Vec3 lo(1e9f), hi(-1e9f);
  for (const Vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  // The teapot's well-known bounds: bottom at z = 0 and the lid's knob at
  // 3.15, the body 2 in radius at its widest, the handle out to x = -3 and
  // the spout's tip at x = 3.434.
  EXPECT_NEAR(hi.z - lo.z, 3.15f, 1e-4f);
  EXPECT_NEAR(hi.z + lo.z, 0.0f, 1e-4f);  // centred
  EXPECT_NEAR(hi.x, 3.434f, 1e-3f);
  EXPECT_NEAR(lo.x, -3.0f, 1e-3f);
  EXPECT_NEAR(hi.y, 2.0f, 1e-3f);
  EXPECT_NEAR(lo.y, -2.0f, 1e-3f);
  // 32 patches of 12 x 12 quads, less the triangles collapsed at the knob and the bottom.
  EXPECT_LT(m.triangle_count(), 32u * 2 * 144);
  EXPECT_GT(m.triangle_count(), 32u * 2 * 144 - 8 * 12 - 1);
}

// How far the normals are from perpendicular to the mesh's edges: the
// largest and the mean |N . e| over every edge e from a vertex.
std::pair<double, double> off_perpendicular(const Mesh& m) {
  double worst = 0, sum = 0;
  std::size_t edges = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto a = m.indices[3 * t + k], b = m.indices[3 * t + (k + 1) % 3];
      const Vec3 e = m.positions[b] - m.positions[a];
      if (glm::length(e) < 1e-6f) continue;
      const double off = std::abs(glm::dot(m.normals[a], glm::normalize(e)));
      worst = std::max(worst, off), sum += off, ++edges;
    }
  return {worst, sum / double(edges)};
}

TEST(Teapot, NormalsComeFromThePatchesAndPointOutward) {
  const Mesh m = make_teapot(32);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  double volume = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t v[3] = {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
    const Vec3 a = m.positions[v[0]], b = m.positions[v[1]], c = m.positions[v[2]];
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    const Vec3 face = glm::cross(b - a, c - a);
    if (glm::length(face) < 1e-6f) continue;  // slivers beside the knob and the bottom's centre
    // Winding agrees with the normals.
    EXPECT_GT(glm::dot(face, m.normals[v[0]] + m.normals[v[1]] + m.normals[v[2]]), 0.0f) << "triangle " << t;
  }
  for (const Vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  EXPECT_GT(volume, 0.0);  // outward: the enclosed volume counts positive
  // Where the patches collapse to a point on the axis, the normal is the limit: straight up or down.
  std::size_t top = 0, bottom = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (m.positions[i].z > m.positions[top].z) top = i;
    if (m.positions[i].z < m.positions[bottom].z) bottom = i;
  }
  EXPECT_EQ(m.normals[top], Vec3(0, 0, 1));
  EXPECT_EQ(m.normals[bottom], Vec3(0, 0, -1));
}

TEST(Teapot, NormalsArePerpendicularToTheSurface) {
  // The normal at a vertex is perpendicular to the surface, so to the edges
  // from it up to the surface's curvature over one edge: the departure halves
  // as the edges halve (it is largest at the spout's lip).
  const auto [worst64, mean64] = off_perpendicular(make_teapot(64));
  const auto [worst128, mean128] = off_perpendicular(make_teapot(128));
  EXPECT_LT(worst64, 0.25);
  EXPECT_LT(mean64, 0.015);
  EXPECT_LT(worst128, 0.55 * worst64);
  EXPECT_LT(mean128, 0.55 * mean64);
}

}  // namespace
}  // namespace glint

