// Replays every input the fuzzers ever crashed or hung on (and their seeds)
// through the same code the fuzz targets run: none may crash.
#include "fuzz/fuzz_bodies.hpp"
#include "platform/platform.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The folders of a target's inputs: its regressions and its seeds (the scene
// target is seeded with the conformance scenes).
std::vector<fs::path> input_dirs(const std::string& target) {
  const fs::path tests = fs::path(GLINT_SOURCE_DIR) / "tests";
  std::vector<fs::path> dirs = {tests / "fuzz" / "regressions" / target, tests / "fuzz" / "seeds" / target};
  if (target == "scene") dirs.push_back(tests / "conformance");
  if (target == "image") dirs.push_back(tests / "conformance" / "textures");
  if (target == "spectral")  // seeded with colord-data's own files
    for (const char* d : {"/usr/share/colord/cmf", "/usr/share/colord/illuminant", "/usr/share/colord/ref"})
      dirs.push_back(d);
  return dirs;
}

std::size_t replay(const char* target, void (*one)(const std::uint8_t*, std::size_t)) {
  std::size_t count = 0;
  for (const fs::path& dir : input_dirs(target)) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().filename() == ".gitkeep") continue;
      // Inputs that hang a reader only an isolating platform layer can stop.
      if (std::string(target) == "model" && !glint::platform::isolates() &&
          e.path().filename().string().rfind("timeout-", 0) == 0)
        continue;
      if (std::string(target) == "scene" && e.path().extension() != ".json" && dir.filename() == "conformance")
        continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(e.path().string());
      one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++count;
    }
  }
  return count;
}

TEST(FuzzRegressions, SceneInputs) { EXPECT_GT(replay("scene", glint::fuzz::scene_one), 0u); }
TEST(FuzzRegressions, ObjInputs) { EXPECT_GT(replay("obj", glint::fuzz::obj_one), 0u); }
TEST(FuzzRegressions, RenderInputs) { EXPECT_GT(replay("render", glint::fuzz::render_one), 0u); }
TEST(FuzzRegressions, ExplorerInputs) { EXPECT_GT(replay("explorer", glint::fuzz::explorer_one), 0u); }
TEST(FuzzRegressions, SpectralInputs) { EXPECT_GT(replay("spectral", glint::fuzz::spectral_one), 0u); }
TEST(FuzzRegressions, ManifestInputs) { EXPECT_GT(replay("manifest", glint::fuzz::manifest_one), 0u); }
TEST(FuzzRegressions, ImageInputs) { EXPECT_GT(replay("image", glint::fuzz::image_one), 0u); }
TEST(FuzzRegressions, ModelReplyInputs) { EXPECT_GT(replay("model_reply", glint::fuzz::reply_one), 0u); }
TEST(FuzzRegressions, ModelInputs) { EXPECT_GT(replay("model", glint::fuzz::model_one), 0u); }

}  // namespace
