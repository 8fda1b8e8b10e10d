// The shading explorer's engine (web/session.cpp), natively: its scene
// document, its errors, the bare-model scene it writes, the probe and the lobe
// against the library's closed forms.
#include "session.hpp"

#include "glint/render.hpp"
#include "glint/terms.hpp"

#include "scratch.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

Vec3 vec3_of(const Json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()}; }

// The probe works each term out with its numbers: each factor is the closed
// form's (the material's and the lights' values, B, N.L, f_s, the
// attenuation 1 / (a + b r + c r^2) and spot factor from r and the spot
// angle), and their product is the term the renderer sums; the sum, its
// clamp and its byte are the pixel drawn.
TEST(Explorer, ProbeWorksTheEquationOut) {
  Session s = default_session();
  const Scene scene = default_scene();
  ASSERT_EQ(s.set("lights[1].intensity", "1.5"), "");
  ASSERT_EQ(s.render("render", 0), "");
  const Json p = Json::parse(s.probe(560, 250));
  ASSERT_TRUE(p["hit"]);
  const Material& m = scene.objects[1].material;
  EXPECT_EQ(vec3_of(p["material"]["diffuse"]), Vec3(m.diffuse));
  EXPECT_EQ(p["material"]["shininess"].get<float>(), m.shininess);
  EXPECT_EQ(p["space"], "eye");
  const Vec3 P = vec3_of(p["P"]), N = vec3_of(p["N"]);
  Vec3 sum = Vec3(m.emission) + Vec3(m.ambient) * Vec3(scene.light_model.ambient);
  std::vector<Light> lights = eye_space_lights(scene);
  lights[1] = with_intensity(lights[1], 1.5f);
  ASSERT_EQ(p["lights"].size(), lights.size());
  for (std::size_t j = 0; j < lights.size(); ++j) {
    SCOPED_TRACE("light " + std::to_string(j));
    const Light& l = lights[j];
    const Json& pl = p["lights"][j];
    EXPECT_EQ(vec3_of(pl["light"]["diffuse"]), Vec3(l.diffuse));  // the intensity applied
    const bool positional = l.position.w != 0.0f;
    const Vec3 to_light = positional ? glm::normalize(Vec3(l.position) - P) : glm::normalize(Vec3(l.position));
    const float r = positional ? glm::length(Vec3(l.position) - P) : 0.0f;
    const float att = positional ? 1.0f / (l.constant_attenuation + l.linear_attenuation * r +
                                           l.quadratic_attenuation * r * r)
                                 : 1.0f;
    float spot = 1.0f;
    if (positional && l.spot_cutoff != 180.0f) {
      const float cos_angle = glm::dot(-to_light, glm::normalize(l.spot_direction));
      EXPECT_NEAR(pl["spotAngle"].get<float>(), glm::degrees(std::acos(cos_angle)), 1e-3f);
      spot = cos_angle >= std::cos(glm::radians(l.spot_cutoff)) ? std::pow(std::max(cos_angle, 0.0f), l.spot_exponent)
                                                                : 0.0f;
    } else {
      EXPECT_TRUE(pl["spotAngle"].is_null());
    }
    if (positional) {
      EXPECT_NEAR(pl["distance"].get<float>(), r, 1e-5f * r);
    }
    const float n_dot_l = glm::dot(N, to_light);
    const float b = n_dot_l > 0.0f ? 1.0f : 0.0f;
    const Vec3 h = glm::normalize(to_light + Vec3(0, 0, 1));
    const float fs = b > 0.0f ? std::pow(std::max(glm::dot(N, h), 0.0f), m.shininess) : 0.0f;
    const Vec3 diffuse = Vec3(m.diffuse) * Vec3(l.diffuse) * b * std::max(n_dot_l, 0.0f) * att * spot;
    const Vec3 specular = Vec3(m.specular) * Vec3(l.specular) * b * fs * att * spot;
    const Vec3 ambient = att * spot * Vec3(m.ambient) * Vec3(l.ambient);
    const Json& w = pl["worked"];
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(vec3_of(w["diffuse"]["value"])[c], diffuse[c], 2e-5f);
      EXPECT_NEAR(vec3_of(w["specular"]["value"])[c], specular[c], 2e-4f);
      EXPECT_NEAR(vec3_of(w["ambient"]["value"])[c], ambient[c], 1e-6f);
      EXPECT_NEAR(vec3_of(w["diffuse"]["value"])[c], pl["diffuse"][c].get<float>(), 1e-5f);  // the renderer's term
    }
    EXPECT_NEAR(pl["attenuation"].get<float>(), att, 1e-5f);
    EXPECT_NEAR(pl["spot"].get<float>(), spot, 1e-4f);
    // The text shows the names and the numbers: "diffuse = k_d · I_Ld · ... = 0.8 · ... = 0.4775".
    const std::string text = w["diffuse"]["text"];
    EXPECT_EQ(text.rfind("diffuse = k_d · I_Ld · B · (N·L) · att · spot = ", 0), 0u) << text;
    char last[32];
    std::snprintf(last, sizeof last, "%.4g", static_cast<double>(diffuse.x) + 0.0);
    if (diffuse.x == diffuse.y && diffuse.y == diffuse.z) {
      EXPECT_EQ(text.substr(text.rfind("= ") + 2), last) << text;
    }
    sum += ambient + diffuse + specular;
  }
  EXPECT_NE(p["worked"]["sum"].get<std::string>().find("I = k_e + k_a I_La + ambient_0"), std::string::npos);
  // The byte the worked equation ends in is the pixel drawn.
  const std::string byte = p["worked"]["byte"];
  const Json& pixel = p["pixel"];
  EXPECT_EQ(byte.substr(byte.rfind("= ") + 2), std::to_string(pixel[0].get<int>()) + " " +
                                                   std::to_string(pixel[1].get<int>()) + " " +
                                                   std::to_string(pixel[2].get<int>()));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(p["sum"][c].get<float>(), sum[c], 2e-4f);
}

// Gouraud: the weighted vertex colors worked out, and the triangle's corners
// on the screen around the probed pixel; normals: the color drawn is (N + 1) / 2.
TEST(Explorer, ProbeOfGouraudAndNormals) {
  Session s = default_session();
  ASSERT_EQ(s.set("shading", "gouraud"), "");
  ASSERT_EQ(s.render("render", 0), "");
  Json p = Json::parse(s.probe(560, 250));
  ASSERT_TRUE(p["hit"]);
  EXPECT_EQ(p["worked"]["interpolation"].get<std::string>().rfind("c = w0 c0 + w1 c1 + w2 c2 = ", 0), 0u);
  ASSERT_EQ(p["corners"].size(), 3u);
  float lo_x = 1e9f, hi_x = -1e9f, lo_y = 1e9f, hi_y = -1e9f;
  for (const Json& c : p["corners"])
    lo_x = std::min(lo_x, c[0].get<float>()), hi_x = std::max(hi_x, c[0].get<float>()),
    lo_y = std::min(lo_y, c[1].get<float>()), hi_y = std::max(hi_y, c[1].get<float>());
  EXPECT_LE(lo_x, 560.5f);
  EXPECT_GE(hi_x, 560.5f);
  EXPECT_LE(lo_y, 250.5f);
  EXPECT_GE(hi_y, 250.5f);
  ASSERT_EQ(s.set("shading", "normals"), "");
  ASSERT_EQ(s.render("render", 0), "");
  p = Json::parse(s.probe(560, 250));
  ASSERT_TRUE(p["hit"]);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(std::round(p["color"][c].get<float>() * 255.0f), p["pixel"][c].get<int>(), 1.0);
    EXPECT_NEAR(p["color"][c].get<float>(), 0.5f * p["N"][c].get<float>() + 0.5f, 1e-6f);
  }
}

// On a surface of revolution, the normal the lecture derives from the profile,
// N along (z' cos theta, z' sin theta, -r'), is the renderer's N (up to the
// interpolation between the mesh's vertices), and r(t), z(t) lie at the point.
TEST(Explorer, ProbeOfARevolvedSurfaceDerivesItsNormal) {
  Session s;
  const std::filesystem::path vase = source_dir / "examples" / "vase-phong.json";
  ASSERT_EQ(s.load(slurp(vase), vase.string()), "");
  ASSERT_EQ(s.render("render", 0), "");
  int probed = 0;
  for (int y = 40; y < 260; y += 20)
    for (int x = 60; x < 200; x += 20) {
      const Json p = Json::parse(s.probe(x, y));
      if (!p["hit"] || !p.contains("revolve")) continue;
      ++probed;
      const Json& r = p["revolve"];
      EXPECT_LT(r["angleToRenderer"].get<float>(), 3.0f) << x << "," << y;
      // The mesh's interpolated normal; a back face (two-sided) is lit with its negation.
      const Vec3 n = vec3_of(r["N"]), renderer = vec3_of(r["rendererN"]);
      EXPECT_EQ(renderer * (p["front"].get<bool>() ? 1.0f : -1.0f), vec3_of(p["N"]));
      EXPECT_GT(glm::dot(n, renderer), 0.998f) << x << "," << y;
      const Vec3 no = vec3_of(r["Nobject"]);
      const float theta = glm::radians(r["theta"].get<float>()), dr = r["dr"], dz = r["dz"];
      const Vec3 expected = glm::normalize(Vec3(dz * std::cos(theta), dz * std::sin(theta), -dr));
      EXPECT_GT(std::abs(glm::dot(no, expected)), 0.99999f);
      EXPECT_GE(r["r"].get<float>(), 0.0f);
      EXPECT_NE(r["worked"].get<std::string>().find("(z′ cos θ, z′ sin θ, −r′)"), std::string::npos);
    }
  EXPECT_GT(probed, 10);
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
