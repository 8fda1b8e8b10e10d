// The gallery: every example scene re-rendered against its committed image.
#include "conformance.hpp"
#include "glint/image.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace glint {
namespace {

// Every example scene re-rendered matches its committed image within the
// conformance tolerance, so the examples cannot rot.
TEST(Examples, MatchTheirCommittedImages) {
  const auto dir = std::filesystem::path(GLINT_SOURCE_DIR) / "examples";
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    const Image ours = render(load_scene(e.path()));
    const Image committed = read_png(std::filesystem::path(e.path()).replace_extension(".png"));
    ASSERT_EQ(ours.width, committed.width);
    ASSERT_EQ(ours.height, committed.height);
    const testing::ImageDiff d = testing::compare(ours, committed, 2);
    std::printf("[example] %-20s %8.1f ppm\n", e.path().stem().c_str(), d.ppm());
    EXPECT_LE(d.ppm(), 100.0);
    ++count;
  }
  EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace glint
