// The command line: exit codes, one-line errors, no half-written output.
#include "glint/image.hpp"

#include <gtest/gtest.h>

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

TEST_F(Cli, HelpForEachCommand) {
  for (const char* args : {"--help", "render --help", "bench --help", "materials --help"}) {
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
  Result r = run("render -o '" + (dir / "nodir" / "x.png").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("directory does not exist"), std::string::npos) << r.err;
  r = run("render -o '" + (dir / "x.jpg").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown image format"), std::string::npos) << r.err;
}

}  // namespace
