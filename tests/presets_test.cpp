// Material presets: the table's numbers, the lecture's guidance, scene files.
#include "glint/presets.hpp"
#include "glint/render.hpp"

#include <gtest/gtest.h>

namespace glint {
namespace {

TEST(Presets, TheClassicTable) {
  EXPECT_EQ(material_presets().size(), 32u);
  const auto brass = find_material_preset("brass");
  ASSERT_TRUE(brass);
  EXPECT_EQ(Vec3(brass->diffuse), Vec3(0.780392f, 0.568627f, 0.113725f));
  EXPECT_NEAR(brass->shininess, 27.8974f, 1e-3f);  // 0.21794872 x 128
  for (const char* name : {"bronze",         "polished-bronze", "chrome",
                           "copper",         "polished-copper", "gold",
                           "polished-gold",  "silver",          "polished-silver",
                           "pewter",         "emerald",         "jade",
                           "obsidian",       "pearl",           "ruby",
                           "turquoise",      "black-plastic",   "cyan-plastic",
                           "green-plastic",  "red-plastic",     "white-plastic",
                           "yellow-plastic", "black-rubber",    "cyan-rubber",
                           "green-rubber",   "red-rubber",      "white-rubber",
                           "yellow-rubber"})
    EXPECT_TRUE(find_material_preset(name)) << name;
  EXPECT_FALSE(find_material_preset("unobtainium"));
}

TEST(Presets, TheLecturesGuidance) {
  const Vec3 color{0.8f, 0.5f, 0.2f};
  const Material m = metal(color), p = plastic(color), q = planet(color);
  // Metal: k_d small and k_s large, both the metal's color; large n_s.
  EXPECT_LT(m.diffuse.r, m.specular.r);
  EXPECT_FLOAT_EQ(m.specular.g / m.specular.r, color.g / color.r);
  EXPECT_FLOAT_EQ(m.diffuse.b / m.diffuse.r, color.b / color.r);
  EXPECT_GT(m.shininess, p.shininess);
  // Plastic: k_d in the plastic's color, k_s white (grey); medium n_s.
  EXPECT_FLOAT_EQ(p.diffuse.g / p.diffuse.r, color.g / color.r);
  EXPECT_EQ(p.specular.r, p.specular.b);
  EXPECT_GT(p.shininess, 0.0f);
  // Planet: n_s 0, k_s 0.
  EXPECT_EQ(q.shininess, 0.0f);
  EXPECT_EQ(Vec3(q.specular), Vec3(0.0f));
}

TEST(Presets, InScenes) {
  const auto file = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "conformance" / "x.json";
  const Scene s = parse_scene(R"({"objects": [{"mesh": "meshes/sphere.obj", "material": "preset:gold",
                                               "backMaterial": "preset:planet"}]})",
                              file);
  EXPECT_EQ(s.objects[0].material.specular, find_material_preset("gold")->specular);
  EXPECT_EQ(s.objects[0].back_material.shininess, 0.0f);
  try {
    parse_scene(R"({"objects": [{"mesh": "meshes/sphere.obj", "material": "preset:glod"}]})", file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.describe().find("no material preset named 'glod' (did you mean 'preset:gold'?)"), std::string::npos)
        << e.describe();
    EXPECT_NE(e.describe().find("at objects[0].material"), std::string::npos);
  }
}

}  // namespace
}  // namespace glint
