// The conformance suite: every scene under tests/conformance/ rendered by glint
// and by Mesa (llvmpipe), with at most 100 pixels per million differing by
// more than 2 levels in any channel.
#include "conformance.hpp"
#include "reference/gl_reference.hpp"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace glint::testing {

namespace {

constexpr int tolerance = 2;       // levels of 255
constexpr double bar_ppm = 100.0;  // pixels per million allowed over the tolerance

std::filesystem::path conformance_dir() { return std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "conformance"; }

std::vector<std::string> scene_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(conformance_dir()))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Conformance : public ::testing::TestWithParam<std::string> {};

// Every scene is rendered on every SIMD target compiled in and the CPU has,
// on one thread and on all of them; each must meet the bar. The line printed
// gives the worst of them.
TEST_P(Conformance, MatchesMesa) {
  const std::string name = GetParam();
  const Scene scene = load_scene(conformance_dir() / (name + ".json"));
  reference::GlPath path;
  // srgb-* scenes are drawn into sRGB framebuffers (GL_FRAMEBUFFER_SRGB; glint: RenderOptions::srgb).
  const bool srgb = name.rfind("srgb-", 0) == 0;
  const Image mesa = reference::render_gl(scene, {.srgb = srgb}, &path);
  const int all = static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
  ImageDiff worst;
  std::string worst_config;
  Image worst_image;
  int configs = 0;
  for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (const int threads : {1, all}) {
      const Image ours = render(scene, {.srgb = srgb, .threads = threads});
      ASSERT_EQ(ours.width, mesa.width);
      ASSERT_EQ(ours.height, mesa.height);
      const ImageDiff d = compare(ours, mesa, tolerance);
      const std::string config =
          std::string(hwy::TargetName(target)) + ", " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "");
      ++configs;
      if (configs == 1 || d.over > worst.over || (d.over == worst.over && d.max_difference > worst.max_difference))
        worst = d, worst_config = config, worst_image = ours;
      EXPECT_LE(d.ppm(), bar_ppm) << "scene " << name << " on " << config << ": " << d.ppm()
                                  << " ppm differ from Mesa by more than " << tolerance << " levels";
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  std::printf("[conformance] %-28s %8.1f ppm  (%zu of %zu pixels > %d levels, max %d; worst of %d: %s; Mesa %s)\n",
              name.c_str(), worst.ppm(), worst.over, worst.pixels, tolerance, worst.max_difference, configs,
              worst_config.c_str(), reference::to_string(path).c_str());
  const char* keep = std::getenv("GLINT_CONFORMANCE_IMAGES");
  if (worst.ppm() > bar_ppm || keep) {
    const std::filesystem::path out = std::filesystem::current_path() / "conformance-diffs";
    std::filesystem::create_directories(out);
    write_image(worst_image, out / (name + "-glint.png"));
    write_image(mesa, out / (name + "-mesa.png"));
    write_image(diff_image(worst_image, mesa, tolerance), out / (name + "-diff.png"));
    if (worst.ppm() > bar_ppm)
      ADD_FAILURE() << "scene " << name << ": diff image " << (out / (name + "-diff.png")).string();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Conformance, ::testing::ValuesIn(scene_names()), [](const auto& param_info) {
  std::string n = param_info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

// A binary PPM (P6, 255) as the WebAssembly tests write it.
Image read_ppm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int max = 0;
  Image image;
  in >> magic >> image.width >> image.height >> max;
  in.get();
  if (magic != "P6" || max != 255 || image.width <= 0 || image.height <= 0) return {};
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  in.read(reinterpret_cast<char*>(image.rgb.data()), static_cast<std::streamsize>(image.rgb.size()));
  return in ? image : Image{};
}

// The shading explorer's WebAssembly renders (web/test.sh writes them, with a
// manifest of "scene-file ppm-file" lines, to GLINT_WEB_RENDERS) meet the same
// bar against Mesa as native glint.
TEST(WebAssembly, MatchesMesa) {
  const char* renders = std::getenv("GLINT_WEB_RENDERS");
  if (!renders) GTEST_SKIP() << "GLINT_WEB_RENDERS is not set (web/test.sh sets it)";
  std::ifstream manifest(std::filesystem::path(renders) / "manifest.txt");
  ASSERT_TRUE(manifest) << renders << "/manifest.txt is missing";
  std::string line;
  int scenes = 0;
  while (std::getline(manifest, line)) {
    std::istringstream fields(line);
    std::filesystem::path scene_file, ppm;
    fields >> scene_file >> ppm;
    const std::string name = scene_file.stem().string();
    const Image wasm = read_ppm(ppm);
    ASSERT_GT(wasm.width, 0) << ppm << " is no PPM";
    const Scene scene = load_scene(scene_file);
    if (scene.shading == Shading::normals) continue;  // a debug view of glint's own: no GL equivalent
    if (scene.color == ColorMode::spectral) continue;  // OpenGL computes per channel: no reference
    const Image mesa = reference::render_gl(scene);
    ASSERT_EQ(wasm.width, mesa.width) << name;
    ASSERT_EQ(wasm.height, mesa.height) << name;
    const ImageDiff d = compare(wasm, mesa, tolerance);
    std::printf("[conformance] %-28s %8.1f ppm  (%zu of %zu pixels > %d levels, max %d; WebAssembly)\n",
                name.c_str(), d.ppm(), d.over, d.pixels, tolerance, d.max_difference);
    if (d.ppm() > bar_ppm) {
      const std::filesystem::path out = std::filesystem::current_path() / "conformance-diffs";
      std::filesystem::create_directories(out);
      write_image(diff_image(wasm, mesa, tolerance), out / (name + "-wasm-diff.png"));
      ADD_FAILURE() << "scene " << name << " (WebAssembly): " << d.ppm() << " ppm differ from Mesa by more than "
                    << tolerance << " levels; diff image " << (out / (name + "-wasm-diff.png")).string();
    }
    ++scenes;
  }
  EXPECT_GT(scenes, 0) << "the manifest names no render";
}

}  // namespace
}  // namespace glint::testing
