// The command line: exit codes, one-line errors, no half-written output.
#include "glint/image.hpp"
#include "glint/version.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include <sys/wait.h>
#include <chrono>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("glint_cli_test_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  Result run(const std::string& args) {
    const std::string cmd = std::string("'") + GLINT_BINARY + "' " + args + " >'" + (dir / "out.txt").string() +
                            "' 2>'" + (dir / "err.txt").string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "out.txt"), slurp(dir / "err.txt")};
  }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  }

  // A bad input: exit 2, one line on stderr starting "glint: error: " and
  // containing `words`, and no image written.
  void expect_bad(const std::string& args, const std::string& words) {
    SCOPED_TRACE(args);
    const Result r = run(args + " -o '" + (dir / "img.png").string() + "'");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("glint: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "img.png"));
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".img.png"), std::string::npos) << "temporary left behind";
  }
};

const std::string sphere_obj = std::string(GLINT_SOURCE_DIR) + "/tests/conformance/meshes/sphere.obj";

TEST_F(Cli, RendersTheDefaultSceneWithNoArguments) {
  const std::string cmd = "cd '" + dir.string() + "' && '" + GLINT_BINARY + "' >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const glint::Image img = glint::read_png(dir / "default.png");
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 600);
}

TEST_F(Cli, RendersSceneFilesToPngAndPpm) {
  const auto scene = write("s.json", R"({"width": 40, "height": 30, "lights": [{}],
    "objects": [{"mesh": ")" + sphere_obj +
                                         R"("}]})");
  Result r = run("render '" + scene.string() + "' -o '" + (dir / "a.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(glint::read_png(dir / "a.png").width, 40);
  r = run("render '" + scene.string() + "' -o '" + (dir / "a.ppm").string() +
          "' --width 20 --height 10 --model lambert --shading flat");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir / "a.ppm").rfind("P6\n20 10\n255\n", 0), 0u);
}

TEST_F(Cli, RendersABareObj) {
  const Result r = run("render '" + sphere_obj + "' -o '" + (dir / "m.png").string() + "' --width 64 --height 48");
  ASSERT_EQ(r.code, 0) << r.err;
  const glint::Image img = glint::read_png(dir / "m.png");
  // The model is framed: the centre is lit, the corner is background.
  EXPECT_NE(img.pixel(32, 24)[0], img.pixel(0, 0)[0]);
}

TEST_F(Cli, MoreThreadsThanCoresRenderQuietlyAndAlike) {
  // Above the core count oneTBB would warn and keep to its default pool.
  const unsigned many = std::max(2u, std::thread::hardware_concurrency()) + 3;
  const std::string args = "render '" + sphere_obj + "' --width 200 --height 150 -o '";
  Result r = run(args + (dir / "one.png").string() + "' --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(args + (dir / "many.png").string() + "' --threads " + std::to_string(many));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(slurp(dir / "one.png"), slurp(dir / "many.png")) << "the same image, and the same PNG bytes";
}

TEST_F(Cli, TexturesThatAreNoImagesAreOneLineErrors) {
  const std::string head = R"({"width": 16, "height": 16, "lights": [{}], "objects": [{"sphere": {}, "material": )";
  expect_bad("render '" + write("a.json", head + R"({"texture": "gone.png"}}]})").string() + "'",
             "cannot open texture file");
  write("bad.png", "\x89PNG\r\n\x1a\nthis is not the rest of a PNG");
  expect_bad("render '" + write("b.json", head + R"({"texture": "bad.png"}}]})").string() + "'", "damaged PNG");
  write("bad.jpg", "\xff\xd8\xff\xe0 and then nothing a JPEG has");
  expect_bad("render '" + write("c.json", head + R"({"texture": "bad.jpg"}}]})").string() + "'", "damaged JPEG");
  // An OBJ whose MTL names a damaged image: the same error, for a bare model and its thumbnail.
  write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd bad.png\n");
  const fs::path obj = write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
  expect_bad("render '" + obj.string() + "'", (dir / "bad.png").string() + ": damaged PNG");
  const Result r = run("thumbnail '" + obj.string() + "' '" + (dir / "t.png").string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "t.png"));
  // A textured scene renders.
  fs::copy_file(std::string(GLINT_SOURCE_DIR) + "/tests/conformance/textures/checker.png", dir / "c.png");
  const Result ok = run("render '" + write("d.json", head + R"({"texture": "c.png"}}]})").string() + "' -o '" +
                        (dir / "d.png").string() + "'");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST_F(Cli, BenchPrintsMsPerFrameLast) {
  const Result r = run("bench --frames 2 --width 64 --height 48");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto last = r.out.rfind("ms_per_frame: ");
  ASSERT_NE(last, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\n', last), r.out.size() - 1);
  EXPECT_NE(r.out.find("raster_ms: "), std::string::npos);
}

TEST_F(Cli, MaterialsListsThePresets) {
  const Result r = run("materials");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"brass", "polished-gold", "yellow-rubber", "metal", "plastic", "planet"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

TEST_F(Cli, VersionIsTheProjectsAndTheLibrarysVersion) {
  const Result r = run("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, std::string("glint ") + GLINT_PROJECT_VERSION + "\n");
  EXPECT_EQ(std::string(glint::version()), GLINT_PROJECT_VERSION);
}

TEST_F(Cli, HelpForEachCommand) {
  for (const char* args : {"--help", "render --help", "bench --help", "materials --help", "terms --help", "brdf --help",
                           "sweep --help", "compare --help", "spectrum --help", "thumbnail --help"}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << args;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args;
  }
}

TEST_F(Cli, BadInputsExitTwoWithOneLine) {
  const auto syntax = write("syntax.json", "{\n  \"width\": 10,,\n}");
  expect_bad("render '" + syntax.string() + "'", "syntax.json:2:15: invalid JSON");
  const auto key = write("key.json", R"({"lights": [{"specullar": [1,1,1]}], "objects": []})");
  expect_bad("render '" + key.string() + "'", "did you mean 'specular'?) at lights[0].specullar");
  const auto obj = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expect_bad("render '" + obj.string() + "'", "bad.obj:4:7: vertex index 9 is out of range");
  const auto uses_obj = write("uses.json", R"({"objects": [{"mesh": "bad.obj"}]})");
  expect_bad("render '" + uses_obj.string() + "'", "bad.obj:4:7:");
  expect_bad("render '" + (dir / "missing.json").string() + "'", "missing.json: cannot open scene file");
  expect_bad("render --width 0", "--width");
  expect_bad("render --width abc", "--width");
  expect_bad("render --model shiny", "--model: unknown model 'shiny'");
  expect_bad("render --shading smooth", "--shading: unknown shading");
  expect_bad("render --samples 2", "--samples: 2 is not 1 or 4");
  const auto samples = write("samples.json", R"({"samples": 8, "objects": []})");
  expect_bad("render '" + samples.string() + "'",
             "samples.json: must be 1 or 4 (4: OpenGL multisampling), found 8 at samples");
  expect_bad("render --frobnicate", "frobnicate");
  expect_bad("render --max-memory 12parsecs", "--max-memory");
  expect_bad("render --width 100000 --height 100000", "over the limit of 4096 MiB (--max-memory)");
  expect_bad("render --width 200 --height 200 --max-memory 100KiB", "--max-memory");
}

TEST_F(Cli, MeshesOverTheMemoryLimitAreRefused) {
  expect_bad("render '" + sphere_obj + "' --max-memory 10KiB", "the mesh needs more than the memory limit");
}

TEST_F(Cli, InterruptEndsPromptlyAndWritesNothing) {
  // A big render, interrupted a moment after it starts.
  const fs::path out = dir / "big.png";
  const std::string cmd = "timeout --preserve-status -s INT 0.3 '" + std::string(GLINT_BINARY) +
                          "' render --width 12000 --height 12000 -o '" + out.string() + "' 2>'" +
                          (dir / "err.txt").string() + "'";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(dir / "err.txt");
  EXPECT_LT(seconds, 5.0);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(slurp(dir / "err.txt").find("interrupted"), std::string::npos);
}

TEST_F(Cli, BadOutputPathsExitTwoBeforeRendering) {
  write("file", "not a folder");
  Result r = run("render -o '" + (dir / "file" / "x.png").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not a directory"), std::string::npos) << r.err;
  r = run("render -o '" + (dir / "x.jpg").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown image format"), std::string::npos) << r.err;
}

const std::string small_scene = R"({"width": 48, "height": 36, "camera": {"eye": [0, 0, 4]},
  "lights": [{"position": [1, 1, 1, 0], "diffuse": [0.6, 0.6, 0.6]}],
  "objects": [{"sphere": {"radius": 1}, "material": {"diffuse": [0.6, 0.3, 0.2], "specular": [0.3, 0.3, 0.3],
                                                    "shininess": 20}}]})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

// -o into folders that do not exist yet makes them (as docs/teaching.md's
// `-o out/terms` expects), for every command that writes; a failed command
// makes none.
TEST_F(Cli, MissingFoldersAreMade) {
  const auto scene = write("s.json", small_scene);
  EXPECT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "a" / "b" / "x.png").string() + "'").code, 0);
  EXPECT_TRUE(fs::is_regular_file(dir / "a" / "b" / "x.png"));
  EXPECT_EQ(run("terms '" + scene.string() + "' -o '" + (dir / "terms" / "t4").string() + "'").code, 0);
  EXPECT_TRUE(fs::is_regular_file(dir / "terms" / "t4-sheet.png"));
  EXPECT_EQ(run("sweep '" + scene.string() + "' --vary shading=flat,phong -o '" + (dir / "s" / "w.png").string() + "'")
                .code,
            0);
  EXPECT_TRUE(fs::is_regular_file(dir / "s" / "w.png"));
  EXPECT_EQ(run("brdf -o '" + (dir / "plots" / "lobe.svg").string() + "'").code, 0);
  EXPECT_TRUE(fs::is_regular_file(dir / "plots" / "lobe.svg"));
  const auto bad = write("bad.json", replaced(small_scene, "\"shininess\": 20", "\"shininess\": -1"));
  EXPECT_EQ(run("render '" + bad.string() + "' -o '" + (dir / "never" / "x.png").string() + "'").code, 2);
  EXPECT_FALSE(fs::exists(dir / "never"));
}

// One size alone keeps the scene's aspect; --scale multiplies both sides.
TEST_F(Cli, OneSizeKeepsTheAspect) {
  const auto scene = write("s.json", small_scene);  // 48 x 36
  const auto size = [&](const std::string& flags) {
    const Result r = run("render '" + scene.string() + "' " + flags + " -o '" + (dir / "z.png").string() + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    const glint::Image image = glint::read_png(dir / "z.png");
    return std::pair{image.width, image.height};
  };
  EXPECT_EQ(size("--width 96"), std::pair(96, 72));
  EXPECT_EQ(size("--height 18"), std::pair(24, 18));
  EXPECT_EQ(size("--width 100"), std::pair(100, 75));
  EXPECT_EQ(size("--width 50 --height 50"), std::pair(50, 50));
  EXPECT_EQ(size("--scale 2"), std::pair(96, 72));
  EXPECT_EQ(size("--width 100 --scale 0.5"), std::pair(50, 38));  // 37.5 rounds up
  // The scaled render is the scene rendered at that size.
  const auto big = write("big.json", replaced(replaced(small_scene, "\"width\": 48", "\"width\": 96"),
                                              "\"height\": 36", "\"height\": 72"));
  ASSERT_EQ(run("render '" + big.string() + "' -o '" + (dir / "big.png").string() + "'").code, 0);
  ASSERT_EQ(run("render '" + scene.string() + "' --scale 2 -o '" + (dir / "scaled.png").string() + "'").code, 0);
  EXPECT_EQ(glint::read_png(dir / "big.png").rgb, glint::read_png(dir / "scaled.png").rgb);
  expect_bad("render '" + scene.string() + "' --scale 0", "--scale");
}

// --caption: the render (or the sheet) as before, a caption strip under it.
TEST_F(Cli, CaptionGoesUnderTheImage) {
  const auto scene = write("s.json", small_scene);
  ASSERT_EQ(run("render '" + scene.string() + "' --width 240 -o '" + (dir / "plain.png").string() + "'").code, 0);
  ASSERT_EQ(run("render '" + scene.string() + "' --width 240 --caption 'Iteration 3: k_s and n_s, the highlight' -o '" +
                (dir / "cap.png").string() + "'")
                .code,
            0);
  const glint::Image plain = glint::read_png(dir / "plain.png"), cap = glint::read_png(dir / "cap.png");
  ASSERT_EQ(cap.width, plain.width);
  ASSERT_GT(cap.height, plain.height);
  EXPECT_TRUE(std::equal(plain.rgb.begin(), plain.rgb.end(), cap.rgb.begin()));  // the image's rows untouched
  // Some ink in the strip.
  EXPECT_TRUE(std::any_of(cap.rgb.begin() + static_cast<std::ptrdiff_t>(plain.rgb.size()), cap.rgb.end(),
                          [](std::uint8_t b) { return b < 128; }));
  ASSERT_EQ(run("sweep '" + scene.string() + "' --vary shading=flat,phong -o '" + (dir / "s1.png").string() + "'").code,
            0);
  ASSERT_EQ(run("sweep '" + scene.string() + "' --vary shading=flat,phong --caption 'flat and phong' -o '" +
                (dir / "s2.png").string() + "'")
                .code,
            0);
  EXPECT_GT(glint::read_png(dir / "s2.png").height, glint::read_png(dir / "s1.png").height);
}

// A preset's or a named material's field set with -D applies to that object,
// the other fields the preset's: the same pixels as writing them out.
TEST_F(Cli, DefineOverridesOneFieldOfAPreset) {
  const std::string preset = replaced(small_scene, R"({"diffuse": [0.6, 0.3, 0.2], "specular": [0.3, 0.3, 0.3],
                                                    "shininess": 20})", "\"preset:gold\"");
  const auto scene = write("p.json", preset);
  const Result r = run("render '" + scene.string() + "' -D objects[0].material.shininess=10 -o '" +
                       (dir / "p.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto spelled = write("q.json", replaced(preset, "\"preset:gold\"", R"({"base": "preset:gold", "shininess": 10})"));
  ASSERT_EQ(run("render '" + spelled.string() + "' -o '" + (dir / "q.png").string() + "'").code, 0);
  EXPECT_EQ(glint::read_png(dir / "p.png").rgb, glint::read_png(dir / "q.png").rgb);
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "g.png").string() + "'").code, 0);
  EXPECT_NE(glint::read_png(dir / "p.png").rgb, glint::read_png(dir / "g.png").rgb);
}


TEST_F(Cli, DefineIsTheFileWithThatValue) {
  const auto scene = write("s.json", small_scene);
  const auto edited = write("e.json", replaced(small_scene, "\"shininess\": 20", "\"shininess\": 90"));
  ASSERT_EQ(run("render '" + scene.string() + "' -D objects[0].material.shininess=90 -D model=phong -o '" +
                (dir / "d.png").string() + "'")
                .code,
            0);
  ASSERT_EQ(run("render '" + edited.string() + "' --model phong -o '" + (dir / "e.png").string() + "'").code, 0);
  EXPECT_EQ(glint::read_png(dir / "d.png").rgb, glint::read_png(dir / "e.png").rgb);
  expect_bad("render '" + scene.string() + "' -D objects[3].material.shininess=9", "at objects[3]");
  expect_bad("render '" + scene.string() + "' -D objects[0].material.shininess=high",
             "expected a number, found a string at objects[0].material.shininess");
  expect_bad("render '" + scene.string() + "' -D shininess", "-D: 'shininess' is not PATH=VALUE");
  expect_bad("render '" + sphere_obj + "' -D model=phong", "overrides need a scene file");
}

TEST_F(Cli, TermsWritesEachTermAndTheSum) {
  const auto scene = write("s.json", small_scene);
  const std::string prefix = (dir / "t").string();
  const Result r = run("terms '" + scene.string() + "' --float --boost -o '" + prefix + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* term : {"emission", "ambient-global", "ambient-lights", "diffuse", "specular", "sum"}) {
    EXPECT_TRUE(fs::exists(prefix + "-" + term + ".png")) << term;
    EXPECT_TRUE(fs::exists(prefix + "-" + term + ".pfm")) << term;
  }
  EXPECT_TRUE(fs::exists(prefix + "-sheet.png"));
  // The float terms add up to the float sum; rounded, it is the render.
  glint::FloatImage sum = glint::read_pfm(prefix + "-emission.pfm");
  for (const char* term : {"ambient-global", "ambient-lights", "diffuse", "specular"}) {
    const glint::FloatImage t = glint::read_pfm(prefix + "-" + term + ".pfm");
    for (std::size_t i = 0; i < sum.rgb.size(); ++i) sum.rgb[i] += t.rgb[i];
  }
  const glint::FloatImage expected = glint::read_pfm(prefix + "-sum.pfm");
  ASSERT_EQ(sum.rgb.size(), expected.rgb.size());
  for (std::size_t i = 0; i < sum.rgb.size(); ++i) ASSERT_NEAR(sum.rgb[i], expected.rgb[i], 1e-6f) << i;
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "r.png").string() + "'").code, 0);
  EXPECT_EQ(glint::read_png(prefix + "-sum.png").rgb, glint::read_png(dir / "r.png").rgb);
  EXPECT_NE(r.out.find("differs from the render: 0"), std::string::npos) << r.out;
  expect_bad("terms '" + scene.string() + "' --shading normals", "no lighting terms");
  // --boost brightens the faint terms in the sheet only; the term files stay as drawn.
  const std::string plain = (dir / "p").string();
  ASSERT_EQ(run("terms '" + scene.string() + "' -o '" + plain + "'").code, 0);
  EXPECT_EQ(glint::read_png(plain + "-ambient-global.png").rgb, glint::read_png(prefix + "-ambient-global.png").rgb);
  EXPECT_NE(glint::read_png(plain + "-sheet.png").rgb, glint::read_png(prefix + "-sheet.png").rgb);
}

TEST_F(Cli, BrdfPlotsLobes) {
  Result r = run("brdf --model phong,blinn-phong --ns 5,50 --theta-in 30 -o '" + (dir / "l.svg").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir / "l.svg").find("<svg"), std::string::npos);
  // One table row per lobe, each peaking at the mirror angle.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 6) << r.out;
  r = run("brdf --ns 10 -o '" + (dir / "l.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(glint::read_png(dir / "l.png").width, 900);
  r = run("brdf --3d --ns 10 --width 96 --height 72 -o '" + (dir / "l3.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(glint::read_png(dir / "l3.png").width, 96);
  expect_bad("brdf --ns 1,x", "--ns: 'x' is not a number");
  expect_bad("brdf --theta-in 90", "--theta-in: 90 is out of range");
  expect_bad("brdf --kd -1", "--kd");
  expect_bad("brdf --model emissive", "has no lobe to plot");
}

TEST_F(Cli, SweepWritesASheet) {
  const auto scene = write("s.json", small_scene);
  const Result r = run("sweep '" + scene.string() +
                       "' --vary objects[0].material.shininess=5,50 --vary 'objects[0].material.diffuse=[1,0,0],[0,1,0]' "
                       "-o '" +
                       (dir / "sw.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 x 2 cells"), std::string::npos) << r.out;
  EXPECT_GT(glint::read_png(dir / "sw.png").width, 2 * 48);
  expect_bad("sweep '" + scene.string() + "' --vary lights[4].diffuse=[1,1,1]", "at lights[4]");
  expect_bad("sweep '" + scene.string() + "' --vary shading=flat,smooth", "unknown shading \"smooth\"");
  expect_bad("sweep '" + scene.string() + "' --vary shading", "is not PATH=v1,v2");
  expect_bad("sweep '" + sphere_obj + "' --vary shading=flat", "needs a scene file");
}

TEST_F(Cli, CompareShowsDifferences) {
  const auto scene = write("s.json", small_scene);
  Result r = run("compare '" + scene.string() + "' --by model -o '" + (dir / "c.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("|blinn-phong − phong|"), std::string::npos) << r.out;
  r = run("compare '" + scene.string() + "' -o '" + (dir / "c2.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("|gouraud − phong|"), std::string::npos) << r.out;
  expect_bad("compare '" + scene.string() + "' --by colour", "--by: unknown 'colour'");
}

const std::string spectral_scene = R"({"width": 48, "height": 36, "camera": {"eye": [0, 0, 4]}, "color": "spectral",
  "lights": [{"position": [1, 1, 1, 0], "diffuse": "spectrum:F2", "specular": "spectrum:A"}],
  "objects": [{"sphere": {"radius": 1}, "material": {"diffuse": "spectrum:TCS09", "specular": [0.3, 0.3, 0.3],
                                                    "shininess": 20}}]})";

TEST_F(Cli, SpectralColorRendersComparesPlotsAndSplitsTerms) {
  const auto scene = write("s.json", spectral_scene);
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "s.png").string() + "'").code, 0);
  ASSERT_EQ(run("render '" + scene.string() + "' --color rgb -o '" + (dir / "r.png").string() + "'").code, 0);
  const auto plain = write("p.json", replaced(spectral_scene, R"("color": "spectral",)", ""));
  ASSERT_EQ(run("render '" + plain.string() + "' --color spectral -o '" + (dir / "p.png").string() + "'").code, 0);
  EXPECT_EQ(glint::read_png(dir / "s.png").rgb, glint::read_png(dir / "p.png").rgb);
  EXPECT_NE(glint::read_png(dir / "s.png").rgb, glint::read_png(dir / "r.png").rgb);

  Result r = run("compare '" + scene.string() + "' --by color -o '" + (dir / "c.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("|rgb − spectral|"), std::string::npos) << r.out;

  r = run("terms '" + scene.string() + "' -o '" + (dir / "t").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("differs from the render: 0"), std::string::npos) << r.out;
  EXPECT_EQ(glint::read_png(dir / "t-sum.png").rgb, glint::read_png(dir / "s.png").rgb);

  for (const char* plot : {"sp.svg", "sp.png"}) {
    r = run("spectrum '" + scene.string() + "' --object 0 -o '" + (dir / plot).string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("per wavelength: ("), std::string::npos) << r.out;
  }
  EXPECT_NE(slurp(dir / "sp.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(glint::read_png(dir / "sp.png").width, 900);

  expect_bad("render --color cmyk", "--color: unknown color 'cmyk' (rgb, spectral)");
  expect_bad("spectrum '" + scene.string() + "' --object 3", "--object 3: the scene has 1 objects");
  r = run("spectrum '" + scene.string() + "' -o '" + (dir / "x.txt").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("x.txt: unknown plot format (use .svg or .png)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.txt"));
  const auto bad = write("b.json", replaced(spectral_scene, "spectrum:F2", "spectrum:F13"));
  expect_bad("render '" + bad.string() + "'", "no spectrum named 'F13'");
  setenv("GLINT_COLORD_DIR", (dir / "none").c_str(), 1);
  expect_bad("render --color spectral", "--color spectral needs the CIE tables: ");
  expect_bad("render '" + scene.string() + "'", "spectral color needs the CIE tables: ");
  unsetenv("GLINT_COLORD_DIR");
}

TEST_F(Cli, BareModelsAreFramedByUpAxisAndView) {
  const fs::path out = dir / "m.png";
  for (const char* flags : {"--up +Z", "--up -x --view left", "--view top", "--view bottom --crease 10"}) {
    const Result r = run("render '" + sphere_obj + "' " + flags + " --width 64 --height 48 -o '" + out.string() + "'");
    ASSERT_EQ(r.code, 0) << flags << ": " << r.err;
    EXPECT_EQ(glint::read_png(out).width, 64);
  }
  // The view changes the picture; the up axis turns it.
  ASSERT_EQ(run("render '" + sphere_obj + "' --view front -o '" + (dir / "a.png").string() + "'").code, 0);
  ASSERT_EQ(run("render '" + sphere_obj + "' --view front --up +X -o '" + (dir / "b.png").string() + "'").code, 0);
  EXPECT_NE(glint::read_png(dir / "a.png").rgb, glint::read_png(dir / "b.png").rgb);
  expect_bad("render '" + sphere_obj + "' --up +W", "--up: '+W' is not an axis (+X, -X, +Y, -Y, +Z, -Z)");
  expect_bad("render '" + sphere_obj + "' --view side", "--view: unknown view 'side'");
  expect_bad("render '" + sphere_obj + "' --crease 200", "--crease");
  const auto scene = write("s.json", small_scene);
  expect_bad("render '" + scene.string() + "' --view top",
             "--view frames a bare model (a model file: .obj, .stl, .ply, .gltf, ...)");
  expect_bad("render --up +Z",
             "--up frames a bare model (a model file: .obj, .stl, .ply, .gltf, ...); the default scene is a scene with "
             "its own camera");
}

TEST_F(Cli, RenderWritesPngToStandardOutputAndNothingElse) {
  const auto scene = write("s.json", small_scene);
  Result r = run("render '" + scene.string() + "' -o -");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run("render '" + scene.string() + "' -o '" + (dir / "f.png").string() + "'").code, 0);
  EXPECT_EQ(r.out, slurp(dir / "f.png"));
  r = run("render -o -");  // the default scene: no "wrote" line either
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.out.substr(0, 8), "\x89PNG\r\n\x1a\n");
  r = run("render '" + (dir / "missing.json").string() + "' -o -");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  r = run("compare '" + scene.string() + "' -o -");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("-o -: only glint render writes to standard output"), std::string::npos);
}

// The thumbnailer as a file manager's thumbnail factory runs it: the Exec line
// of glint.thumbnailer with a temporary copy of the file and an output path
// in a folder of its own; a failure leaves no file.
TEST_F(Cli, ThumbnailerRunsAsAFileManagerRunsIt) {
  const std::string entry = slurp(fs::path(GLINT_SOURCE_DIR) / "apps/glint/glint.thumbnailer");
  const std::string exec = "Exec=glint thumbnail --size %s %i %o";
  ASSERT_NE(entry.find(exec + "\n"), std::string::npos) << entry;
  EXPECT_NE(entry.find("MimeType=model/obj;"), std::string::npos);
  const auto as_factory = [&](const fs::path& input, int size) {
    std::string args = exec.substr(std::string("Exec=glint ").size());
    const auto put = [&](const std::string& key, const std::string& value) { args.replace(args.find(key), 2, value); };
    put("%s", std::to_string(size));
    put("%i", "'" + input.string() + "'");
    put("%o", "'" + (dir / "out" / "thumb.png").string() + "'");
    fs::create_directories(dir / "out");
    return run(args);
  };
  fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "tests/conformance/meshes/materials.obj", dir / "tmp-1234.obj");
  fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "tests/conformance/meshes/materials.mtl", dir / "materials.mtl");
  Result r = as_factory(dir / "tmp-1234.obj", 128);
  ASSERT_EQ(r.code, 0) << r.err;
  const glint::Image thumb = glint::read_png(dir / "out" / "thumb.png");
  EXPECT_EQ(thumb.width, 128);
  EXPECT_EQ(thumb.height, 128);
  ASSERT_EQ(thumb.alpha.size(), 128u * 128u);
  EXPECT_EQ(thumb.alpha[0], 0);  // transparent around the model
  EXPECT_EQ(thumb.alpha.back(), 0);
  const auto opaque = std::count(thumb.alpha.begin(), thumb.alpha.end(), std::uint8_t{255});
  EXPECT_GT(opaque, 128 * 128 / 5);  // the torus fills the square (its bounding box fitted)
  EXPECT_LT(opaque, 128 * 128 * 9 / 10);
  // 4x multisampled: the silhouette's pixels are partly covered.
  const auto partial = std::count_if(thumb.alpha.begin(), thumb.alpha.end(), [](auto a) { return a > 0 && a < 255; });
  EXPECT_GT(partial, 128);
  // Broken, empty or foreign files: a non-zero exit and no file, nothing half written.
  for (const std::string& bad : {std::string("v 1 2\n"), std::string(), std::string("\xFF\xFEv\0", 4),
                                 std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")}) {
    fs::remove_all(dir / "out");
    std::ofstream(dir / "bad.obj", std::ios::binary) << bad;
    r = as_factory(dir / "bad.obj", 256);
    EXPECT_NE(r.code, 0);
    EXPECT_FALSE(fs::exists(dir / "out" / "thumb.png"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "out"), fs::directory_iterator()), 0) << "a file left behind";
  }
  fs::remove_all(dir / "out");
  r = as_factory(dir / "s.json", 64);
  EXPECT_EQ(r.code, 2);
  r = run("thumbnail --size 0 '" + (dir / "tmp-1234.obj").string() + "' '" + (dir / "t.png").string() + "'");
  EXPECT_EQ(r.code, 2);
}

// Assimp (glint-assimp.so and libassimp) is mapped only by a glint that reads
// a model through it, once however many it reads; a scene of OBJ models and
// shapes never maps it. The dynamic loader's own log (LD_DEBUG=files) names
// every file it maps.
TEST_F(Cli, AssimpIsMappedOnlyWhereAModelNeedsIt) {
  if (!fs::exists(fs::path(GLINT_BINARY).parent_path() / "lib/glint/glint-assimp.so"))
    GTEST_SKIP() << "this build has no assimp module (GLINT_MODELS=OFF, or assimp linked in: the portable layer)";
  const std::string seed = slurp(std::string(GLINT_SOURCE_DIR) + "/tests/fuzz/seeds/model/cube-binary.stl");
  std::ofstream(dir / "cube.stl", std::ios::binary) << seed.substr(1);
  // How many times the loader maps a file whose name holds `name`, running glint with `args`.
  const auto maps = [&](const std::string& args, const std::string& name) {
    const std::string cmd = std::string("LD_DEBUG=files '") + GLINT_BINARY + "' " + args + " >/dev/null 2>'" +
                            (dir / "ld.txt").string() + "' </dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << args;
    const std::string log = slurp(dir / "ld.txt");
    // "file=PATH [0];  generating link map": PATH mapped (the loader names
    // every place it looks in lines of their own).
    std::size_t n = 0;
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) {
      const std::size_t at = line.find("file=");
      if (at == std::string::npos || line.find("generating link map") == std::string::npos) continue;
      n += line.substr(at, line.find(' ', at) - at).find(name) != std::string::npos;
    }
    return n;
  };
  const std::string to = " -o '" + (dir / "img.png").string() + "' --width 32 --height 32";
  EXPECT_EQ(maps("render '" + sphere_obj + "'" + to, "assimp"), 0u) << "an OBJ model maps assimp";
  EXPECT_EQ(maps("render '" + (dir / "cube.stl").string() + "'" + to, "glint-assimp.so"), 1u);
  EXPECT_EQ(maps("render '" + (dir / "cube.stl").string() + "'" + to, "libassimp"), 1u);
  // A batch of three STL models and an OBJ: the module mapped once, for all.
  std::string items;
  for (const char* name : {"a.stl", "b.stl", "sphere", "c.stl"}) {
    const std::string input = std::string(name) == "sphere" ? sphere_obj : (dir / name).string();
    if (input != sphere_obj) fs::copy_file(dir / "cube.stl", input);
    items += "{\"input\": \"" + input + "\", \"output\": \"" + name + ".png\"}\n";
  }
  write("items.jsonl", items);
  EXPECT_EQ(maps("batch '" + (dir / "items.jsonl").string() + "' -o '" + dir.string() + "'", "glint-assimp.so"), 1u);
}

}  // namespace
