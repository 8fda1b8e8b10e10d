// The documentation: every relative link in the README and under docs/
// resolves to a file inside the repository, and the README stays short.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path root = fs::weakly_canonical(GLINT_SOURCE_DIR);

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> markdown_files() {
  std::vector<fs::path> files = {root / "README.md", root / "CHANGELOG.md", root / "NOTICE.md",
                                 root / "examples" / "consumer" / "README.md"};
  for (const auto& e : fs::recursive_directory_iterator(root / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  return files;
}

TEST(Docs, EveryLinkResolvesInsideTheRepository) {
  int links = 0;
  for (const fs::path& file : markdown_files()) {
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::string text = slurp(file);
    // [text](target) and ![alt](target)
    for (std::size_t at = text.find("]("); at != std::string::npos; at = text.find("](", at + 2)) {
      const std::size_t end = text.find_first_of(") \n", at + 2);
      if (end == std::string::npos || text[end] != ')') continue;
      std::string target = text.substr(at + 2, end - at - 2);
      if (target.empty()) continue;
      if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 || target[0] == '#') continue;
      target = target.substr(0, target.find('#'));
      const fs::path resolved = fs::weakly_canonical(file.parent_path() / target);
      const std::string rel = fs::relative(resolved, root).string();
      EXPECT_FALSE(rel.empty() || rel.rfind("..", 0) == 0)
          << file << ": " << target << " points outside the repository";
      EXPECT_TRUE(fs::exists(resolved)) << file << ": " << target << " does not exist";
      ++links;
    }
  }
  EXPECT_GT(links, 20);
}

TEST(Docs, TheReadmeIsAtMost200Lines) {
  const std::string text = slurp(root / "README.md");
  EXPECT_LE(std::count(text.begin(), text.end(), '\n'), 200);
}

}  // namespace
