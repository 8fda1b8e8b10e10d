// Model formats through assimp: the same cube in STL (ASCII, binary), PLY,
// glTF, GLB and COLLADA renders as the same OBJ does (where the format has no
// materials), materials map by the documented rule, and damaged or hostile
// files are one-line errors, a hang included.
#include "glint/models.hpp"

#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/texture.hpp"
#include "models/reply.hpp"
#include "platform/platform.hpp"
#include "scratch.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace {

namespace fs = std::filesystem;
const fs::path seeds = fs::path(GLINT_SOURCE_DIR) / "tests/fuzz/seeds/model";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A seed without its first byte (the fuzz target's format choice), as a file.
fs::path seed_file(const fs::path& dir, const std::string& name) {
  const std::string bytes = slurp(seeds / name).substr(1);
  const fs::path out = dir / name;
  std::ofstream(out, std::ios::binary) << bytes;
  return out;
}

constexpr const char* cube_obj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

glint::Image thumbnail(const glint::Mesh& mesh) {
  glint::Framing framing;
  framing.aspect = 1.0f;
  glint::RenderOptions options;
  options.width = options.height = 96;
  return glint::render(glint::scene_for_model(std::make_shared<const glint::Mesh>(mesh), framing), options);
}

TEST(Models, FormatsWithoutMaterialsRenderAsTheSameObj) {
  if (!GLINT_ASSIMP) GTEST_SKIP() << "built without assimp (GLINT_MODELS=OFF)";
  const fs::path dir = glint::testing::scratch_dir("glint-models");
  std::ofstream(dir / "cube.obj") << cube_obj;
  const glint::NormalOptions normals{.crease_angle = glint::model_crease_angle};
  const glint::Image want = thumbnail(glint::load_model(dir / "cube.obj", nullptr, SIZE_MAX, normals));
  for (const char* name : {"cube-ascii.stl", "cube-binary.stl", "cube.ply"}) {
    const glint::Mesh mesh = glint::load_model(seed_file(dir, name), nullptr, SIZE_MAX, normals);
    EXPECT_EQ(mesh.triangle_count(), 12u) << name;
    EXPECT_FALSE(mesh.material) << name << ": STL and PLY have no materials";
    EXPECT_EQ(thumbnail(mesh).rgb, want.rgb) << name << " renders unlike the same cube as OBJ";
  }
  fs::remove_all(dir);
}

// A PLY's vertex colors (uchar red, green, blue) arrive as the mesh's colors,
// and a colored model renders as the same OBJ with `v x y z r g b`.
TEST(Models, VertexColorsAreKept) {
  if (!GLINT_ASSIMP) GTEST_SKIP() << "built without assimp (GLINT_MODELS=OFF)";
  const fs::path dir = glint::testing::scratch_dir("glint-models");
  std::ofstream(dir / "t.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                  "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n";
  const glint::Mesh mesh = glint::load_model(dir / "t.ply");
  ASSERT_EQ(mesh.colors.size(), mesh.positions.size());
  for (std::size_t v = 0; v < 3; ++v) {
    // Each vertex's color is the unit vector of its own channel.
    const int channel = mesh.positions[v].x > 0.5f ? 1 : mesh.positions[v].y > 0.5f ? 2 : 0;
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(mesh.colors[v][c], c == channel ? 1.0f : 0.0f) << v;
  }
  std::ofstream(dir / "t.obj") << "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n";
  EXPECT_EQ(thumbnail(mesh).rgb, thumbnail(glint::load_model(dir / "t.obj")).rgb);
  fs::remove_all(dir);
}

TEST(Models, MaterialsMapByTheRule) {
  if (!GLINT_ASSIMP) GTEST_SKIP() << "built without assimp (GLINT_MODELS=OFF)";
  const fs::path dir = glint::testing::scratch_dir("glint-models");
  for (const char* name : {"cube.gltf", "cube.glb"}) {
    // baseColorFactor (0.8, 0.1, 0.1), metallic 0.2, roughness 0.5, a node translated by (0, 1, 0)
    const glint::Mesh mesh = glint::load_model(seed_file(dir, name));
    ASSERT_TRUE(mesh.material) << name;
    const glint::Material& m = *mesh.material;
    EXPECT_NEAR(m.diffuse.r, 0.8f * 0.8f, 1e-6f) << name;
    EXPECT_NEAR(m.diffuse.g, 0.1f * 0.8f, 1e-6f);
    EXPECT_NEAR(m.ambient.r, m.diffuse.r, 1e-6f);
    EXPECT_NEAR(m.specular.r, 0.04f * 0.8f + 0.8f * 0.2f, 1e-6f);
    EXPECT_NEAR(m.specular.g, 0.04f * 0.8f + 0.1f * 0.2f, 1e-6f);
    const float alpha = 0.5f * 0.5f;
    EXPECT_NEAR(m.shininess, 2.0f / (alpha * alpha) - 2.0f, 1e-3f);
    float min_y = 1e9f;
    for (const glint::Vec3& p : mesh.positions) min_y = std::min(min_y, p.y);
    EXPECT_EQ(min_y, 1.0f) << name << ": the node's translation is applied";
  }
  const glint::Mesh dae = glint::load_model(seed_file(dir, "cube.dae"));
  ASSERT_TRUE(dae.material);
  EXPECT_NEAR(dae.material->diffuse.g, 0.6f, 1e-6f);
  EXPECT_NEAR(dae.material->specular.r, 0.5f, 1e-6f);
  EXPECT_NEAR(dae.material->shininess, 30.0f, 1e-4f);
  fs::remove_all(dir);
}

TEST(Models, TexturesComeWithTheirMaterials) {
  if (!GLINT_ASSIMP) GTEST_SKIP() << "built without assimp (GLINT_MODELS=OFF)";
  const fs::path dir = glint::testing::scratch_dir("glint-models-textures");
  // A quad with TEXCOORD_0 (glTF's v from the top: (0, 1) at its first corner) and
  // a base color texture, the 64 x 64 checker, as a data URI.
  const glint::Mesh embedded = glint::load_model(seed_file(dir, "textured-embedded.gltf"));
  ASSERT_TRUE(embedded.material && embedded.material->texture);
  const glint::Texture& t = *embedded.material->texture;
  EXPECT_EQ(t.levels.front().width, 64);
  EXPECT_EQ(t.levels.size(), 7u);
  const glint::Texture checker =
      glint::make_texture(glint::read_image(fs::path(GLINT_SOURCE_DIR) / "tests/conformance/textures/checker.png"), "");
  EXPECT_EQ(t.levels.front().rgb, checker.levels.front().rgb);
  ASSERT_EQ(embedded.texcoords.size(), embedded.positions.size());
  EXPECT_EQ(embedded.texcoords[0], glint::Vec2(0, 0));  // OpenGL's t, from the bottom
  EXPECT_EQ(embedded.texcoords[2], glint::Vec2(1, 1));
  // The same image as a file beside the model, then missing: a warning, drawn untextured.
  std::string gltf = slurp(seeds / "textured-embedded.gltf").substr(1);
  const std::size_t uri = gltf.find("data:image/png");
  gltf.replace(uri, gltf.find('"', uri) - uri, "c.png");
  std::ofstream(dir / "external.gltf") << gltf;
  fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "tests/conformance/textures/checker.png", dir / "c.png");
  const glint::Mesh external = glint::load_model(dir / "external.gltf");
  ASSERT_TRUE(external.material && external.material->texture);
  EXPECT_EQ(external.material->texture->levels.front().rgb, checker.levels.front().rgb);
  fs::remove(dir / "c.png");
  glint::Warnings warnings;
  const glint::Mesh missing = glint::load_model(dir / "external.gltf", &warnings);
  ASSERT_TRUE(missing.material);
  EXPECT_FALSE(missing.material->texture);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], (dir / "external.gltf").string() + ": texture 'c.png' not found; drawn without it");
  // The same from memory: the same warning.
  glint::Warnings from_memory;
  const glint::Mesh in_memory = glint::load_model_from_memory(gltf, ".gltf", (dir / "external.gltf").string(),
                                                              SIZE_MAX, {}, 30.0, &from_memory);
  EXPECT_FALSE(in_memory.material && in_memory.material->texture);
  EXPECT_EQ(from_memory, warnings);
  // There, but no image: an error naming it.
  std::ofstream(dir / "c.png") << "no picture";
  EXPECT_THROW((void)glint::load_model(dir / "external.gltf"), glint::InputError);
  fs::remove_all(dir);
}

TEST(Models, DamagedFilesAreErrors) {
  if (!GLINT_ASSIMP) GTEST_SKIP() << "built without assimp (GLINT_MODELS=OFF)";
  const fs::path dir = glint::testing::scratch_dir("glint-models");
  const auto error_of = [](const auto& fn) {
    try {
      fn();
    } catch (const glint::InputError& e) {
      return e.describe();
    }
    return std::string("no error");
  };
  std::ofstream(dir / "empty.stl");
  std::ofstream(dir / "junk.glb") << "glTF but not really";
  std::ofstream(dir / "lines.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                      "property float z\nend_header\n0 0 0\n1 1 1\n";
  for (const char* name : {"empty.stl", "junk.glb", "lines.ply", "missing.dae"}) {
    const std::string e = error_of([&] { glint::load_model(dir / name); });
    EXPECT_EQ(e.rfind((dir / name).string() + ": ", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(error_of([&] { glint::load_model(dir / "x.xyz"); }).find("not a model"), std::string::npos);
  // A PLY header assimp never finishes reading (found by fuzz_model): stopped,
  // an error (where the platform layer isolates readers; the portable one runs
  // them in the process, unguarded).
  const fs::path hang = fs::path(GLINT_SOURCE_DIR) / "tests/fuzz/regressions/model";
  for (const auto& e : fs::directory_iterator(hang)) {
    if (!glint::platform::isolates()) break;
    if (e.path().filename().string().rfind("timeout-", 0) != 0) continue;
    const std::string bytes = slurp(e.path()).substr(1);
    const auto start = std::chrono::steady_clock::now();
    const std::string message =
        error_of([&] { glint::load_model_from_memory(bytes, ".ply", "hang.ply", SIZE_MAX, {}, 1.0); });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(message.find("hang.ply: "), std::string::npos) << message;
    EXPECT_LT(seconds, 5.0);
  }
  fs::remove_all(dir);
}

// A module that is missing or not glint's is a one-line error naming the
// model, and the module is found again once the variable is gone. (That a
// glint reading no such model never maps assimp is Cli's
// AssimpIsMappedOnlyWhereAModelNeedsIt.)
TEST(Models, AnAssimpModuleThatDoesNotLoadIsAnError) {
  if (!GLINT_ASSIMP) GTEST_SKIP() << "built without assimp (GLINT_MODELS=OFF)";
  if (!glint::platform::isolates()) GTEST_SKIP() << "the portable platform layer links assimp in";
  const fs::path dir = glint::testing::scratch_dir("glint-models");
  const fs::path cube = seed_file(dir, "cube-binary.stl");
  const auto error_with = [&](const std::string& module) {
    ::setenv("GLINT_ASSIMP_MODULE", module.c_str(), 1);
    std::string e = "no error";
    try {
      glint::load_model(cube);
    } catch (const glint::InputError& error) {
      e = error.describe();
    }
    ::unsetenv("GLINT_ASSIMP_MODULE");
    return e;
  };
  for (const std::string& module : {(dir / "nothing.so").string(), cube.string()}) {
    const std::string e = error_with(module);
    EXPECT_EQ(e.rfind(cube.string() + ": cannot read this format: glint's assimp module", 0), 0u) << e;
    EXPECT_NE(e.find(module), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // No bytes are no model, even where a file has the name they were given.
  const std::string none = [&] {
    try {
      glint::load_model_from_memory("", ".stl", cube.string());
    } catch (const glint::InputError& error) {
      return error.describe();
    }
    return std::string("no error");
  }();
  EXPECT_EQ(none.rfind(cube.string() + ": cannot read the model", 0), 0u) << none;
  // A shared library that is not the module (the C library is always there).
  const std::string libc = error_with("libc.so.6");
  EXPECT_NE(libc.find("libc.so.6 is not glint's assimp module"), std::string::npos) << libc;
  EXPECT_EQ(glint::load_model(cube).triangle_count(), 12u) << "the module is found again without the variable";
  fs::remove_all(dir);
}

TEST(Models, TheThumbnailerNamesEveryFormatsMimeType) {
  const std::string entry = slurp(fs::path(GLINT_SOURCE_DIR) / "apps/glint/glint.thumbnailer");
  for (const glint::ModelFormat& f : glint::model_formats()) {
    EXPECT_TRUE(glint::is_model_file("a" + std::string(f.extension)));
    if (!f.mime.empty()) {
      EXPECT_NE(entry.find(std::string(f.mime) + ";"), std::string::npos) << f.mime;
    }
  }
  EXPECT_TRUE(glint::is_model_file("A.STL"));
  EXPECT_FALSE(glint::is_model_file("a.json"));
}

// What the isolated reader sends home is read as hostile input: a reader
// that a model file took over may send anything. The fuzz seeds (a triangle
// with a warning; two runs with materials, vertex colors, texture
// coordinates and a texture) are read back and written again byte for
// byte; every damage below is a one-line error, never a crash or a broken mesh.
TEST(Models, ReaderRepliesAreReadAsHostileInput) {
  const fs::path dir = fs::path(GLINT_SOURCE_DIR) / "tests/fuzz/seeds/model_reply";
  const std::string triangle = slurp(dir / "triangle.bin"), runs = slurp(dir / "runs-texture.bin");
  glint::Warnings warnings;
  const glint::Mesh t = glint::detail::read_model_reply(triangle, &warnings);
  EXPECT_EQ(t.positions.size(), 3u);
  EXPECT_EQ(t.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(warnings, (glint::Warnings{"a warning"}));
  EXPECT_EQ(glint::detail::write_model_reply(t, warnings), triangle);
  const glint::Mesh r = glint::detail::read_model_reply(runs, nullptr);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[1].first_triangle, 1u);
  ASSERT_TRUE(r.runs[0].material && r.runs[0].material->texture);
  EXPECT_EQ(r.runs[0].material->texture, r.material->texture);  // one texture, sent once
  EXPECT_EQ(r.colors.size(), 6u);
  EXPECT_EQ(glint::detail::write_model_reply(r, {}), runs);

  const auto damaged = [](const std::string& bytes, const char* what) {
    SCOPED_TRACE(what);
    try {
      glint::detail::read_model_reply(bytes, nullptr);
      ADD_FAILURE() << "read";
    } catch (const glint::InputError& e) {
      EXPECT_STREQ(e.what(), "a damaged mesh from the reader");
    }
  };
  for (std::size_t n = 0; n < runs.size(); ++n) damaged(runs.substr(0, n), "cut short");
  // The triangle's layout: warnings (8 + 8 + 9 bytes), positions (8 + 36),
  // normals (8 + 36), colors (8), texcoords (8), indices (8 + 12), textures
  // (8), the material's flag (1), runs (8).
  const std::size_t index_at = 25 + 44 + 44 + 8 + 8 + 8, flag_at = index_at + 12 + 8;
  std::string bad = triangle;
  bad[index_at + 8] = 3;  // the third index past the positions
  damaged(bad, "index past the positions");
  bad = triangle;
  bad[flag_at] = 2;  // no bool
  damaged(bad, "a flag of 2");
  bad = triangle;
  bad[25 + 44] = 2;  // two normals for three positions (and the rest shifted)
  damaged(bad, "normals short");
  bad = triangle;
  bad[25] = static_cast<char>(0xFF);  // a count past the bytes
  damaged(bad, "a count past the bytes");
}

}  // namespace
