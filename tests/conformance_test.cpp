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
  const Image mesa = reference::render_gl(scene, {}, &path);
  const int all = static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
  ImageDiff worst;
  std::string worst_config;
  Image worst_image;
  int configs = 0;
  for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (const int threads : {1, all}) {
      const Image ours = render(scene, {.threads = threads});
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

}  // namespace
}  // namespace glint::testing
