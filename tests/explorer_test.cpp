// The shading explorer's engine (web/session.cpp), natively: its scene
// document, its errors, the bare-model scene it writes, the probe and the lobe
// against the library's closed forms.
#include "session.hpp"

#include "glint/render.hpp"
#include "glint/terms.hpp"

#include "scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace glint::web {
namespace {

using Json = nlohmann::json;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::filesystem::path source_dir = GLINT_SOURCE_DIR;
const std::filesystem::path default_json = source_dir / "web" / "scenes" / "default.json";

Session default_session() {
  Session s;
  EXPECT_EQ(s.load(slurp(default_json), default_json.string()), "");
  return s;
}

TEST(Explorer, DefaultSceneIsTheBuiltInOne) {
  Session s = default_session();
  ASSERT_EQ(s.render("render", 0), "");
  const Image expected = render(default_scene(), {.threads = 1});
  ASSERT_EQ(s.width(0), expected.width);
  EXPECT_EQ(s.rgb(0), expected.rgb);
}

TEST(Explorer, SetKeepsTheDocumentAndRefusesBadValues) {
  Session s = default_session();
  EXPECT_EQ(s.set("objects[1].material", "preset:gold"), "");
  EXPECT_EQ(s.set("lights[0].diffuse", "[0.1,0.2,0.3]"), "");
  const std::string kept = s.scene();
  EXPECT_EQ(Json::parse(kept)["objects"][1]["material"], "preset:gold");
  // Each refusal names the file and the path, and changes nothing.
  EXPECT_EQ(s.set("lights[0].spotCutoff", "100"),
            default_json.string() + ": must be in [0, 90] or exactly 180, found 100 at lights[0].spotCutoff");
  EXPECT_NE(s.set("lights[9].diffuse", "[1,1,1]").find("at lights[9]"), std::string::npos);
  EXPECT_NE(s.set("shading", "phnog").find("did you mean"), std::string::npos);
  EXPECT_EQ(s.scene(), kept);
  // The document renders as a file of its text does.
  ASSERT_EQ(s.render("render", 0), "");
  const Image from_file = render(parse_scene(kept, default_json), {.threads = 1});
  EXPECT_EQ(s.rgb(0), from_file.rgb);
}

TEST(Explorer, ABadFileKeepsTheScene) {
  Session s = default_session();
  const std::string kept = s.scene();
  EXPECT_EQ(s.load("{\"objects\": [}", "bad.json"),
            "bad.json:1:14: invalid JSON: while parsing value - unexpected '}'; "
            "expected '[', '{', or a literal");
  EXPECT_NE(s.load_model("/nonexistent/m.obj").find("/nonexistent/m.obj"), std::string::npos);
  EXPECT_EQ(s.scene(), kept);
  EXPECT_EQ(s.file(), default_json.string());
}

TEST(Explorer, ABareModelIsFramedAsGlintRenderFramesIt) {
  const auto dir = testing::scratch_dir("glint-explorer-model");
  const auto obj = dir / "ring.obj";
  std::ofstream(dir / "ring.mtl") << "newmtl gold\nKa 0.25 0.2 0.07\nKd 0.75 0.6 0.23\nKs 0.63 0.56 0.37\nNs 51.2\n";
  std::ofstream(obj) << "mtllib ring.mtl\nusemtl gold\n" << slurp(source_dir / "tests/conformance/meshes/torus.obj");
  Session s;
  ASSERT_EQ(s.load_model(obj.string()), "");
  ASSERT_EQ(s.render("render", 0), "");
  const Image expected = render(scene_for_model(std::make_shared<const Mesh>(load_obj(obj))), {.threads = 1});
  EXPECT_EQ(s.width(0), expected.width);
  EXPECT_EQ(s.rgb(0), expected.rgb);
  EXPECT_EQ(Json::parse(s.scene())["objects"][0]["mesh"], "ring.obj");
  // A box without normals in three usemtl runs: creased as glint render creases it, each run its material.
  std::ofstream(dir / "box.mtl")
      << "newmtl red\nKd 0.8 0.1 0.1\nnewmtl white\nKd 0.7 0.7 0.7\nnewmtl green\nKd 0.1 0.7 0.1\n";
  std::ofstream(dir / "box.obj") << "mtllib box.mtl\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\n"
                                    "v 1 1 1\nv -1 1 1\nusemtl white\nf 1 4 3 2\nf 1 2 6 5\nusemtl red\nf 1 5 8 4\n"
                                    "usemtl green\nf 2 3 7 6\nusemtl white\nf 4 8 7 3\nf 5 6 7 8\n";
  ASSERT_EQ(s.load_model((dir / "box.obj").string()), "");
  ASSERT_EQ(s.render("render", 0), "");
  NormalOptions creased;
  creased.crease_angle = model_crease_angle;
  const Image box =
      render(scene_for_model(std::make_shared<const Mesh>(load_obj(dir / "box.obj", nullptr, SIZE_MAX, creased))),
             {.threads = 1});
  EXPECT_EQ(s.rgb(0), box.rgb);
}

TEST(Explorer, TermsAndDifference) {
  Session s = default_session();
  ASSERT_EQ(s.render("diffuse", 0), "");
  const Image alone = render(scene_of_term(default_scene(), Term::diffuse), {.threads = 1});
  EXPECT_EQ(s.rgb(0), alone.rgb);
  EXPECT_NE(s.render("glossy", 0).find("unknown view 'glossy'"), std::string::npos);
  ASSERT_EQ(s.render("shading=gouraud", 0), "");
  ASSERT_EQ(s.render("shading=phong", 1), "");
  const Json d = Json::parse(s.difference(0, 1, 2, 0));
  const Difference expected = difference(render(default_scene(), {.shading = Shading::gouraud, .threads = 1}),
                                         render(default_scene(), {.threads = 1}));
  EXPECT_EQ(d["max"], expected.max);
  EXPECT_EQ(d["pixels"], expected.pixels);
  EXPECT_EQ(d["amplify"], expected.amplify);
  EXPECT_EQ(s.rgb(2), expected.image.rgb);
  EXPECT_EQ(s.render("render", 8), "no image slot 8 (there are 8)");
}

TEST(Explorer, ProbeIsTheClosedFormAtThePixel) {
  Session s = default_session();
  const Scene scene = default_scene();
  for (const char* shading : {"phong", "gouraud", "flat"}) {
    ASSERT_EQ(s.set("shading", shading), "");
    ASSERT_EQ(s.render("render", 0), "");
    const Json p = Json::parse(s.probe(560, 250));
    ASSERT_TRUE(p["hit"]) << shading;
    EXPECT_EQ(p["object"], 1);
    const Json& pixel = p["pixel"];
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(std::round(p["color"][c].get<float>() * 255.0f), pixel[c].get<int>(), 1.0) << shading;
    const Json point = p.contains("point") ? p["point"] : p.contains("face") ? p["face"] : p["vertices"][0];
    if (!p.contains("vertices")) {
      EXPECT_EQ(p["N"], point["N"]) << shading;
    }
    const Vec3 P(point["P"][0], point["P"][1], point["P"][2]), N(point["N"][0], point["N"][1], point["N"][2]);
    const ShadeTerms t =
        shade_terms(scene.model, scene.objects[1].material, eye_space_lights(scene), scene.light_model, P, N);
    for (int c = 0; c < 3; ++c) {
      EXPECT_FLOAT_EQ(point["diffuse"][c].get<float>(), t.diffuse[c]);
      EXPECT_FLOAT_EQ(point["specular"][c].get<float>(), t.specular[c]);
      EXPECT_FLOAT_EQ(point["sum"][c].get<float>(), t.sum()[c]);
    }
  }
  EXPECT_FALSE(Json::parse(s.probe(0, 0))["hit"]);  // the background
  EXPECT_FALSE(Json::parse(s.probe(-1, 5))["hit"]);
  EXPECT_FALSE(Json::parse(s.probe(5, 100000))["hit"]);
}

TEST(Explorer, ProbeInSpectralColorIsTheEquationPerWavelength) {
  Session s = default_session();
  ASSERT_EQ(s.set("color", "\"spectral\""), "");
  ASSERT_EQ(s.set("lights[0].diffuse", "\"spectrum:F2\""), "");
  ASSERT_EQ(s.set("materials.plastic.diffuse", "\"spectrum:TCS09\""), "");
  const Scene scene = parse_scene(s.scene(), "explorer.json");
  ASSERT_EQ(scene.color, ColorMode::spectral);
  for (const char* shading : {"phong", "flat"}) {
    ASSERT_EQ(s.set("shading", shading), "");
    ASSERT_EQ(s.render("render", 0), "");
    const Json p = Json::parse(s.probe(560, 250));
    ASSERT_TRUE(p["hit"]) << shading;
    const Json& pixel = p["pixel"];
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(std::round(p["color"][c].get<float>() * 255.0f), pixel[c].get<int>(), 1.0) << shading;
    const Json point = p.contains("point") ? p["point"] : p["face"];
    const Vec3 P(point["P"][0], point["P"][1], point["P"][2]), N(point["N"][0], point["N"][1], point["N"][2]);
    const ShadeTerms t = shade_terms_spectral(scene.model, scene.objects[p["object"].get<int>()].material,
                                              eye_space_lights(scene), scene.light_model, P, N);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(point["diffuse"][c].get<float>(), t.diffuse[c], 1e-5f) << shading;
      EXPECT_NEAR(point["sum"][c].get<float>(), t.sum()[c], 1e-5f) << shading;
    }
  }
}

TEST(Explorer, LobeIsTheBrdf) {
  Session s = default_session();
  const Scene scene = default_scene();
  const Material& m = scene.objects[0].material;
  // theta_out = theta_in on the mirror side: N.H = 1.
  const Json lobe = Json::parse(s.lobe(0, 30.0f, false, 180));
  const float cos_in = std::cos(30.0f * 3.14159265f / 180.0f);
  EXPECT_NEAR(lobe["r"][120].get<float>(), m.diffuse.r * cos_in + m.specular.r, 1e-4);
  EXPECT_NEAR(lobe["g"][0].get<float>(), m.diffuse.g * cos_in, 1e-4);  // grazing: f_s = 0 where N.H^40 vanishes
  EXPECT_EQ(s.lobe(5, 30.0f, false, 180), "null");
}

}  // namespace
}  // namespace glint::web
