// glint::batch: manifests read (both forms, outputs kept inside the output
// folder, errors with their line and column), shards, the JSON trip of items,
// and items run: written as glint::render draws them, skipped when up to
// date, a bad one never stopping the rest, meshes loaded once.
#include "glint/batch.hpp"

#include "glint/image.hpp"
#include "glint/render.hpp"
#include "scratch.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace glint::batch;

const fs::path source_dir(GLINT_SOURCE_DIR);

// Globs match two names, "one" and "two" in place of the '*', without the file system.
std::vector<std::string> two(const std::string& p) {
  std::vector<std::string> out;
  for (const char* word : {"one", "two"}) {
    std::string name = p;
    if (const auto star = name.find('*'); star != std::string::npos) name.replace(star, 1, word);
    out.push_back(name);
  }
  return out;
}

Manifest parse(const std::string& text) { return parse_manifest(text, "in/list.txt", "out", two); }

TEST(Batch, JsonLinesGiveTheirKeys) {
  const Manifest m =
      parse(R"({"input": "a.json", "output": "sub/a.png", "options": {"width": 64, "height": 48, "model": "phong",)"
            R"( "maxMemory": "64MiB", "crease": 30}, "overrides": {"lights[0].diffuse": [1, 0, 0]}})"
            "\n");
  ASSERT_EQ(m.items.size(), 1u);
  const Item& item = m.items[0];
  EXPECT_EQ(item.error, "");
  EXPECT_EQ(item.line, 1u);
  EXPECT_EQ(item.input_path, fs::path("in/a.json"));
  EXPECT_EQ(item.output_path, fs::path("out/sub/a.png"));
  EXPECT_EQ(item.options.width, 64);
  EXPECT_EQ(item.options.height, 48);
  EXPECT_EQ(item.options.model, "phong");
  EXPECT_EQ(item.options.max_memory, std::size_t{64} << 20);
  EXPECT_EQ(item.options.crease, 30.0f);
  ASSERT_EQ(item.overrides.size(), 1u);
  EXPECT_EQ(item.overrides[0].path, "lights[0].diffuse");
  EXPECT_EQ(item.overrides[0].value, "[1,0,0]");
}

TEST(Batch, PlainLinesFilesAndGlobs) {
  const Manifest m = parse("\xEF\xBB\xBF# models\r\n\r\nmodels/x.obj\r\n  models/*.obj  \n/elsewhere/y.obj\n");
  ASSERT_EQ(m.items.size(), 4u);
  EXPECT_EQ(m.items[0].output, "models/x.png");
  EXPECT_EQ(m.items[0].line, 3u);
  EXPECT_EQ(m.items[1].input_path, fs::path("in/models/one.obj"));
  EXPECT_EQ(m.items[1].line, 4u);
  EXPECT_EQ(m.items[2].input_path, fs::path("in/models/two.obj"));
  EXPECT_EQ(m.items[2].output, "models/two.png");
  EXPECT_EQ(m.items[3].output, "y.png") << "an input outside the manifest's folder keeps its file name";
  for (const Item& item : m.items) EXPECT_EQ(item.error, "") << item.output;
}

TEST(Batch, OutputsStayInsideTheFolder) {
  const Manifest m = parse(
      "{\"input\": \"a.obj\", \"output\": \"../a.png\"}\n"
      "{\"input\": \"a.obj\", \"output\": \"x/../../a.png\"}\n"
      "{\"input\": \"a.obj\", \"output\": \"/tmp/a.png\"}\n"
      "{\"input\": \"a.obj\", \"output\": \"a.gif\"}\n"
      "{\"input\": \"a.obj\", \"output\": \"x/./b.png\"}\n"
      "{\"input\": \"b.obj\", \"output\": \"x/b.png\"}\n"
      "{\"input\": \"a.obj\", \"output\": \"x/\"}\n");
  ASSERT_EQ(m.items.size(), 7u);
  EXPECT_NE(m.items[0].error.find("leaves the output folder"), std::string::npos) << m.items[0].error;
  EXPECT_NE(m.items[1].error.find("leaves the output folder"), std::string::npos) << m.items[1].error;
  EXPECT_NE(m.items[2].error.find("absolute path"), std::string::npos) << m.items[2].error;
  EXPECT_NE(m.items[3].error.find("unknown image format"), std::string::npos) << m.items[3].error;
  EXPECT_EQ(m.items[4].error, "");
  EXPECT_NE(m.items[5].error.find("also line 5's"), std::string::npos) << m.items[5].error;
  EXPECT_NE(m.items[6].error, "");
  EXPECT_EQ(m.items[0].error.rfind("in/list.txt:1:", 0), 0u) << m.items[0].error;
}

TEST(Batch, MalformedLinesAreTheirItemsErrors) {
  const Manifest m = parse(
      "a.obj\n"
      "{\"input\": \n"
      "{\"input\": \"a.json\", \"options\": {\"width\": 0}}\n"
      "{\"input\": \"a.json\", \"options\": {\"shininess\": 3}}\n"
      "{\"output\": \"a.png\"}\n"
      "{\"input\": \"a\"} x\n"
      "{\"input\": 7}\n"
      "{\"input\": \"a.json\", \"options\": {\"crease\": 1e999}}\n");
  ASSERT_EQ(m.items.size(), 8u);
  EXPECT_EQ(m.items[0].error, "");
  const std::vector<std::string> words = {
      "not JSON", "[1, 1048576]",      "unknown key 'shininess'",        "missing key 'input'",
      "not JSON", "expected a string", "number overflow parsing '1e999'"};
  for (std::size_t i = 1; i < m.items.size(); ++i) {
    EXPECT_EQ(m.items[i].error.rfind("in/list.txt:" + std::to_string(i + 1) + ":", 0), 0u) << m.items[i].error;
    EXPECT_NE(m.items[i].error.find(words[i - 1]), std::string::npos) << m.items[i].error;
  }
  // The number too large for a double is pointed at: column 43.
  EXPECT_EQ(m.items[7].error.rfind("in/list.txt:8:43:", 0), 0u) << m.items[7].error;
}

TEST(Batch, UnreadableManifestsThrow) {
  for (const std::string& text : {std::string(), std::string("# nothing\n\n"),
                                  std::string("\xFF\xFE"
                                              "a\0",
                                              4),
                                  std::string("a.obj\0b.obj", 11)})
    EXPECT_THROW(parse(text), glint::InputError) << text.size();
  EXPECT_THROW(read_manifest("/nonexistent/list.txt", "out"), glint::InputError);
}

TEST(Batch, ShardsPartitionTheItems) {
  std::string text;
  for (int i = 0; i < 23; ++i) text += "m" + std::to_string(i) + ".obj\n";
  const Manifest m = parse(text);
  std::multiset<std::string> seen;
  for (std::size_t k = 0; k < 4; ++k)
    for (const Item& item : shard(m.items, k, 4)) seen.insert(item.output);
  EXPECT_EQ(seen.size(), 23u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 23u);
  EXPECT_EQ(parse_shard("3/4"), (std::pair<std::size_t, std::size_t>{3, 4}));
  for (const char* bad : {"4/4", "1", "/4", "a/b", "1/0", "-1/4", "1/4x"})
    EXPECT_THROW(parse_shard(bad), glint::InputError) << bad;
}

TEST(Batch, ItemsSurviveJson) {
  const Manifest m = parse(R"({"input": "a.json", "output": "b.png", "options": {"width": 9, "view": "top"},)"
                           R"( "overrides": {"model": "phong"}})"
                           "\n../x.obj\n{\"input\": 1}\n");
  for (const Item& item : m.items) {
    const Item back = item_from_json(to_json(item));
    EXPECT_EQ(back.line, item.line);
    EXPECT_EQ(back.input_path, item.input_path);
    EXPECT_EQ(back.output_path, item.output_path);
    EXPECT_EQ(back.error, item.error);
    EXPECT_EQ(back.options.width, item.options.width);
    EXPECT_EQ(back.options.view, item.options.view);
    ASSERT_EQ(back.overrides.size(), item.overrides.size());
  }
  EXPECT_THROW(item_from_json("{}"), glint::InputError);
}

TEST(Batch, Sizes) {
  EXPECT_EQ(parse_size("512MiB"), std::size_t{512} << 20);
  EXPECT_EQ(parse_size("4G"), std::size_t{4} << 30);
  EXPECT_EQ(parse_size("1000"), 1000u);
  for (const char* bad : {"", "0", "-5", "3XB", "MiB", "1e30GiB"}) EXPECT_FALSE(parse_size(bad)) << bad;
}

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

TEST(Batch, ItemsRenderAsTheLibraryDoes) {
  const fs::path dir = glint::testing::scratch_dir("glint-batch");
  fs::copy_file(source_dir / "tests/conformance/meshes/materials.obj", dir / "a.obj");
  fs::copy_file(source_dir / "tests/conformance/meshes/materials.mtl", dir / "materials.mtl");
  write_text(dir / "scene.json", R"({"width": 40, "height": 30, "lights": [{}], "objects": [{"mesh": "a.obj"}]})");
  write_text(dir / "list.txt",
             "a.obj\nscene.json\n{\"input\": \"scene.json\", \"output\": \"s2.png\", \"options\": {\"samples\": 4}}\n"
             "missing.obj\n");
  const Manifest m = read_manifest(dir / "list.txt", dir / "out");
  ASSERT_EQ(m.items.size(), 4u);
  RunOptions options;
  options.defaults.width = 48, options.defaults.height = 36;
  options.threads = 2;
  std::size_t calls = 0;
  options.on_done = [&](std::size_t, const Result&) { ++calls; };
  const std::vector<Result> results = run(m.items, options);
  EXPECT_EQ(calls, 4u);
  EXPECT_EQ(results[0].status, Status::ok) << results[0].error;
  EXPECT_EQ(results[1].status, Status::ok) << results[1].error;
  EXPECT_EQ(results[2].status, Status::ok) << results[2].error;
  EXPECT_EQ(results[3].status, Status::failed);
  EXPECT_NE(results[3].error.find("missing.obj"), std::string::npos) << results[3].error;
  // The scene's image as glint::render draws it, at the defaults' size.
  glint::RenderOptions size;
  size.width = 48, size.height = 36;
  const glint::Image want = glint::render(glint::load_scene(dir / "scene.json"), size);
  const glint::Image got = glint::read_png(dir / "out/scene.png");
  EXPECT_EQ(got.rgb, want.rgb);
  size.samples = 4;  // an item's options
  EXPECT_EQ(glint::read_png(dir / "out/s2.png").rgb, glint::render(glint::load_scene(dir / "scene.json"), size).rgb);
  // Up to date now: skipped, unless forced.
  EXPECT_EQ(run(m.items, options)[1].status, Status::skipped);
  options.force = true;
  EXPECT_EQ(run(m.items, options)[1].status, Status::ok);
  const std::string text = report(m, m.items, results, "", 1.0);
  EXPECT_NE(text.find("\"failed\": 1"), std::string::npos) << text;
  EXPECT_NE(text.find("\"ok\": 3"), std::string::npos) << text;
  fs::remove_all(dir);
}

TEST(Batch, MeshesAreLoadedOnce) {
  const fs::path dir = glint::testing::scratch_dir("glint-batch");
  fs::copy_file(source_dir / "tests/conformance/meshes/sphere.obj", dir / "s.obj");
  MeshStore store;
  std::vector<std::thread> threads;
  std::vector<std::shared_ptr<const glint::Mesh>> got(8);
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] { got[i] = store.get(dir / "s.obj", nullptr, SIZE_MAX, {}); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(store.loads(), 1u);
  for (const auto& mesh : got) EXPECT_EQ(mesh, got[0]);
  EXPECT_THROW(store.get(dir / "none.obj", nullptr, SIZE_MAX, {}), glint::InputError);
  fs::remove_all(dir);
}

TEST(Batch, StaleTemporariesAreRemoved) {
  const fs::path dir = glint::testing::scratch_dir("glint-batch");
  Item item;
  item.output_path = dir / "a.png";
  write_text(dir / ".a.png.Ab12Cd", "partial");
  write_text(dir / ".b.png.Ab12Cd", "another item's");
  write_text(dir / "a.png", "done");
  remove_stale_temporaries({item});
  EXPECT_FALSE(fs::exists(dir / ".a.png.Ab12Cd"));
  EXPECT_TRUE(fs::exists(dir / ".b.png.Ab12Cd"));
  EXPECT_TRUE(fs::exists(dir / "a.png"));
  fs::remove_all(dir);
}

}  // namespace
