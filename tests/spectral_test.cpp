// Spectral color: the CIE normalisations against numbers computed here from
// colord-data's files, the RGB round trip, the per-wavelength definition
// against the renderer's integrals, the sampling, and bad input.
#include "glint/spectral.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/terms.hpp"

#include "spectral/cie_files.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace glint {
namespace {

const std::filesystem::path here = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "x.json";

Scene parse(const std::string& text) { return parse_scene(text, here); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.describe();
  }
  return "no error";
}

// The numbers of one line of a colord file, read here without glint's parser:
// the line starting with `id` (or the first data line), every number after it.
std::vector<double> raw_values(const std::string& file, const std::string& id = "") {
  std::ifstream in("/usr/share/colord/" + file);
  std::string line;
  bool data = false;
  while (std::getline(in, line)) {
    if (line.rfind("BEGIN_DATA", 0) == 0 && line.rfind("BEGIN_DATA_FORMAT", 0) != 0) {
      data = true;
      continue;
    }
    if (!data || line.empty()) continue;
    std::istringstream s(line);
    std::string first;
    s >> first;
    if (!id.empty() && first != id) continue;
    std::vector<double> out;
    if (id.empty()) out.push_back(std::stod(first));
    double v;
    while (s >> v) out.push_back(v);
    return out;
  }
  return {};
}

TEST(Spectral, WhiteUnderD65IsD65sWhitePointAndSrgbWhite) {
  const Spectrum white{{500.0f}, {1.0f}};
  const Vec3 xyz = spectrum_xyz(white, named_spectrum("D65"));
  // CIE 15:2004 table T.3: D65 (2°) X, Y, Z = 95.04, 100.00, 108.88
  EXPECT_NEAR(xyz.x, 0.9504f, 5e-4f);
  EXPECT_NEAR(xyz.y, 1.0f, 1e-5f);
  EXPECT_NEAR(xyz.z, 1.0888f, 5e-4f);
  const Vec3 rgb = linear_srgb_from_xyz(xyz);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], 1.0f, 1e-3f);
  // At full intensity: a white Lambertian surface facing a D65 light.
  Material m;
  m.ambient = {0, 0, 0, 1};
  m.spectra = std::make_shared<const MaterialSpectra>(MaterialSpectra{.diffuse = white});
  Light l;
  l.spectra = std::make_shared<const LightSpectra>(LightSpectra{.diffuse = named_spectrum("D65")});
  LightModel lm;
  lm.ambient = {0, 0, 0, 1};
  const ShadeTerms t = shade_terms_spectral(IlluminationModel::lambert, m, std::span(&l, 1), lm, {0, 0, 0}, {0, 0, 1});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t.diffuse[c], 1.0f, 1e-3f);
}

TEST(Spectral, EqualEnergyIsAtOneThirdOneThird) {
  for (const Spectrum& e : {named_spectrum("E"), Spectrum{{400.0f}, {1.0f}}}) {
    const Vec3 xyz = spectrum_xyz(e);
    const float sum = xyz.x + xyz.y + xyz.z;
    EXPECT_NEAR(xyz.x / sum, 1.0f / 3.0f, 2e-4f);
    EXPECT_NEAR(xyz.y / sum, 1.0f / 3.0f, 2e-4f);
  }
  EXPECT_NEAR(spectrum_xyz(Spectrum{{400.0f}, {1.0f}}).y, 1.0f, 1e-6f);
}

TEST(Spectral, TestColorSampleUnderD65MatchesTheCieSum) {
  // CIE 15:2004 §7.1: X = k Σ R(λ) S(λ) x̄(λ) Δλ, k = 1 / Σ S(λ) ȳ(λ) Δλ,
  // summed here at the files' 5 nm over 360-830 nm.
  const std::vector<double> r = raw_values("ref/CIE-TCS.sp", "TCS05");  // 360..830
  const std::vector<double> d65 = raw_values("illuminant/CIE-D65.sp");  // 300..830
  std::vector<std::vector<double>> cmf;
  {
    std::ifstream in("/usr/share/colord/cmf/CIE1931-2deg-XYZ.cmf");
    std::string line;
    bool data = false;
    while (std::getline(in, line) && cmf.size() < 3) {
      if (line == "BEGIN_DATA")
        data = true;
      else if (data && line.find_first_of("0123456789") != std::string::npos) {
        std::istringstream s(line);
        std::vector<double> v;
        double x;
        while (s >> x) v.push_back(x);
        cmf.push_back(v);
      }
    }
  }
  ASSERT_EQ(r.size(), 95u);
  ASSERT_EQ(d65.size(), 107u);
  ASSERT_EQ(cmf.size(), 3u);
  double xyz[3] = {0, 0, 0}, k = 0;
  for (std::size_t i = 0; i < 95; ++i) {
    const double s = d65[i + 12];  // 360 nm is the 13th value from 300
    for (int c = 0; c < 3; ++c) xyz[c] += r[i] * s * cmf[c][i];
    k += s * cmf[1][i];
  }
  const Vec3 got = spectrum_xyz(named_spectrum("TCS05"), named_spectrum("D65"));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], xyz[c] / k, 2e-4) << "XYZ component " << c;
}

TEST(Spectral, RgbRoundTripsThroughSmitsSpectra) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Vec3> colors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}, {0, 0, 0}};
  for (int i = 0; i < 50; ++i) colors.push_back({u(random), u(random), u(random)});
  for (const Vec3 c : colors) {
    const Vec3 reflected = rgb_of_reflectance(reflectance_from_rgb(c));
    const Vec3 emitted = rgb_of_light(light_from_rgb(c));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(reflected[k], c[k], 2e-5f) << c.r << " " << c.g << " " << c.b;
      EXPECT_NEAR(emitted[k], c[k], 2e-5f) << c.r << " " << c.g << " " << c.b;
    }
  }
  // The spectra stay close to [0, 1] (Smits' bins, adjusted).
  for (const Vec3 c : colors) {
    const Spectrum s = reflectance_from_rgb(c);
    for (float v : s.value) EXPECT_TRUE(v > -0.06f && v < 1.06f) << v;
  }
  // White is D65 itself.
  const Spectrum w = light_from_rgb({1, 1, 1}), d65 = named_spectrum("D65");
  for (float nm = 360; nm <= 830; nm += 5) EXPECT_NEAR(w.at(nm), d65.at(nm), 2e-3f * d65.at(nm) + 1e-6f) << nm;
}

// Materials and lights of every kind: spectra, RGB, both.
struct Lit {
  Material material;
  std::vector<Light> lights;
  LightModel light_model;
};

Lit mixed_setup() {
  Lit s;
  s.material.emission = {0.05f, 0.02f, 0.0f, 1.0f};
  s.material.ambient = {0.3f, 0.2f, 0.1f, 1.0f};
  s.material.specular = {0.6f, 0.6f, 0.6f, 1.0f};
  s.material.shininess = 30.0f;
  s.material.spectra = std::make_shared<const MaterialSpectra>(
      MaterialSpectra{.diffuse = named_spectrum("TCS03"), .specular = Spectrum{{400, 550, 700}, {0.2f, 0.9f, 0.4f}}});
  Light directional;
  directional.position = {1, 2, 3, 0};
  directional.spectra = std::make_shared<const LightSpectra>(
      LightSpectra{.ambient = named_spectrum("F2"), .diffuse = named_spectrum("A")});
  directional.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  Light spot;
  spot.position = {0.5f, 1.0f, 2.0f, 1.0f};
  spot.diffuse = {0.2f, 0.7f, 1.0f, 1.0f};
  spot.spot_direction = {-0.2f, -0.4f, -1.0f};
  spot.spot_cutoff = 50.0f, spot.spot_exponent = 4.0f;
  spot.linear_attenuation = 0.3f, spot.quadratic_attenuation = 0.1f;
  s.lights = {directional, spot};
  s.light_model.ambient_spectrum = std::make_shared<const Spectrum>(named_spectrum("F11"));
  s.light_model.local_viewer = true;
  return s;
}

TEST(Spectral, IntegralsOnceEqualTheEquationPerWavelength) {
  const Lit s = mixed_setup();
  const SpectralLighting lit = spectral_lighting(s.material, s.lights, s.light_model);
  std::mt19937 random(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (IlluminationModel model : {IlluminationModel::emissive, IlluminationModel::ambient, IlluminationModel::lambert,
                                  IlluminationModel::blinn_phong, IlluminationModel::phong})
    for (int i = 0; i < 40; ++i) {
      const Vec3 p(u(random), u(random), u(random) - 1.0f);
      const Vec3 n = glm::normalize(Vec3(u(random), u(random), u(random) + 1.5f));
      const ShadeTerms want = shade_terms_spectral(model, s.material, s.lights, s.light_model, p, n);
      const ShadeTerms got = shade_terms(model, lit.material, lit.lights, lit.light_model, p, n);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(got.emission[c], want.emission[c], 1e-5f);
        EXPECT_NEAR(got.ambient[c], want.ambient[c], 1e-5f);
        EXPECT_NEAR(got.diffuse[c], want.diffuse[c], 1e-5f);
        EXPECT_NEAR(got.specular[c], want.specular[c], 1e-5f);
      }
    }
}

const std::string spectral_scene = R"({
  "width": 96, "height": 72, "color": "spectral", "camera": {"eye": [0, 0, 4]},
  "lightModel": {"ambient": "spectrum:F11"},
  "lights": [{"position": [2, 3, 4, 0], "diffuse": "spectrum:F2", "specular": "spectrum:A"},
             {"position": [-2, 1, 2, 1], "diffuse": [[400, 0.2], [500, 1.5], [650, 0.3]], "attenuation": [1, 0.2, 0]}],
  "objects": [{"sphere": {}, "material": {"diffuse": "spectrum:TCS09", "ambient": "spectrum:TCS12",
               "specular": [0.5, 0.5, 0.5], "shininess": 30}, "transform": [{"translate": [-0.6, 0, 0]}]},
              {"torus": {}, "material": {"diffuse": [0.2, 0.6, 0.9], "emission": "spectrum:D50"},
               "transform": [{"translate": [0.8, 0, 0]}, {"scale": [0.1, 0.1, 0.1]}]}]})";

TEST(Spectral, FinerSamplingChangesTheImageByUnderOneLevel) {
  const Scene scene = parse(spectral_scene);
  for (Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    RenderOptions coarse, fine;
    coarse.shading = fine.shading = shading;
    fine.spectral_sampling.step = 1.0f;
    const FloatImage a = render_unclamped(scene, coarse), b = render_unclamped(scene, fine);
    float worst = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, std::fabs(a.rgb[i] - b.rgb[i]));
    std::printf("[spectral] %-8s 1 nm against 5 nm: largest change %.3f of a level\n",
                std::string(to_string(shading)).c_str(), double(worst) * 255.0);
    EXPECT_LT(worst * 255.0f, 1.0f) << to_string(shading);
    EXPECT_GT(worst, 0.0f) << "the sampling must reach the render";
  }
}

TEST(Spectral, GreySpectraUnderD65RenderAsRgb) {
  // Grey reflectances under D65 (RGB white) give their RGB render within a level.
  const std::string rgb = R"({"width": 80, "height": 60, "lightModel": {"ambient": [0.2, 0.2, 0.2]},
    "lights": [{"position": [2, 3, 4, 0]}, {"position": [-1, 1, 2, 1], "diffuse": [0.5, 0.5, 0.5],
                "attenuation": [1, 0.3, 0], "spotDirection": [0.3, -0.3, -1], "spotCutoff": 40}],
    "objects": [{"sphere": {}, "material": {"diffuse": [0.7, 0.7, 0.7], "specular": [0.4, 0.4, 0.4],
                 "shininess": 20, "emission": [0.05, 0.05, 0.05]}}]})";
  const Scene scene = parse(rgb);
  for (Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
    RenderOptions o, s;
    o.shading = s.shading = shading;
    s.color = ColorMode::spectral;
    const Image a = render(scene, o), b = render(scene, s);
    int worst = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
    EXPECT_LE(worst, 1) << to_string(shading);
  }
}

TEST(Spectral, RenderedPixelsAreThePerWavelengthEquation) {
  // A flat-shaded plane facing the camera: every pixel is one face lit at its
  // centroid, so the pixel is shade_terms_spectral there.
  const Scene scene = parse(R"({"width": 16, "height": 16, "color": "spectral", "shading": "flat",
    "camera": {"eye": [0, 0, 3]}, "lights": [{"position": [0.3, 0.2, 1, 0], "diffuse": "spectrum:F7",
    "specular": [[380, 1], [780, 0.2]]}],
    "objects": [{"plane": {"size": 20},
                 "material": {"diffuse": "spectrum:TCS10", "specular": [0.3, 0.3, 0.3], "shininess": 5}}]})");
  const FloatImage img = render_unclamped(scene);
  const std::vector<Light> lights = eye_space_lights(scene);
  const Object& o = scene.objects[0];
  // The plane's faces: find the centroid of the face under the center pixel.
  const Mesh& mesh = *o.mesh;
  const Mat4 eye_from_object = eye_from_world(scene.camera) * world_from_object(o.transform);
  bool found = false;
  for (std::size_t f = 0; f < mesh.triangle_count() && !found; ++f) {
    const Vec3 c = (mesh.positions[mesh.indices[3 * f]] + mesh.positions[mesh.indices[3 * f + 1]] +
                    mesh.positions[mesh.indices[3 * f + 2]]) /
                   3.0f;
    const Vec3 eye = Vec3(eye_from_object * Vec4(c, 1.0f));
    const Vec3 n =
        glm::normalize(normal_matrix(eye_from_object) *
                       glm::cross(mesh.positions[mesh.indices[3 * f + 1]] - mesh.positions[mesh.indices[3 * f]],
                                  mesh.positions[mesh.indices[3 * f + 2]] - mesh.positions[mesh.indices[3 * f]]));
    const Vec3 want = shade_terms_spectral(scene.model, o.material, lights, scene.light_model, eye, n).sum();
    // Some pixel of the image has exactly this face's color.
    for (std::size_t i = 0; i < img.rgb.size() && !found; i += 3)
      found = std::fabs(img.rgb[i] - want.r) < 1e-5f && std::fabs(img.rgb[i + 1] - want.g) < 1e-5f &&
              std::fabs(img.rgb[i + 2] - want.b) < 1e-5f;
  }
  EXPECT_TRUE(found);
}

TEST(Spectral, TermsAddUpToTheUnclampedRender) {
  const Scene scene = parse(spectral_scene);
  const FloatImage all = render_unclamped(scene);
  std::vector<float> sum(all.rgb.size(), 0.0f);
  for (Term t : all_terms) {
    const FloatImage part = render_unclamped(scene_of_term(scene, t));
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += part.rgb[i];
  }
  float worst = 0;
  for (std::size_t i = 0; i < sum.size(); ++i) worst = std::max(worst, std::fabs(sum[i] - all.rgb[i]));
  EXPECT_LT(worst, 1e-5f);
  // Each term is really apart: the diffuse term alone differs from the whole.
  const FloatImage diffuse = render_unclamped(scene_of_term(scene, Term::diffuse));
  EXPECT_NE(diffuse.rgb, all.rgb);
}

TEST(Spectral, SpectraInRgbScenesStandForTheirColor) {
  const Scene s = parse(R"({"lights": [{"diffuse": "spectrum:D65", "specular": "spectrum:A"}],
    "objects": [{"sphere": {}, "material": {"diffuse": "spectrum:TCS05"}}]})");
  EXPECT_EQ(s.color, ColorMode::rgb);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.lights[0].light.diffuse[c], 1.0f, 1e-3f);
  EXPECT_GT(s.lights[0].light.specular.r, s.lights[0].light.specular.b);  // A is reddish
  const Vec3 tcs = rgb_of_reflectance(named_spectrum("TCS05"));
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(s.objects[0].material.diffuse[c], tcs[c]);
  ASSERT_TRUE(s.objects[0].material.spectra);
  EXPECT_TRUE(s.objects[0].material.spectra->diffuse.has_value());
  EXPECT_FALSE(s.objects[0].material.spectra->ambient.has_value());
}

TEST(Spectral, BadSpectraAreOneLineErrors) {
  const auto with = [](const std::string& diffuse) {
    return R"({"color": "spectral", "objects": [{"sphere": {}, "material": {"diffuse": )" + diffuse + "}}]}";
  };
  const std::string at = " at objects[0].material.diffuse";
  EXPECT_NE(error_of(with(R"("spectrum:D66")")).find("no spectrum named 'D66' (did you mean 'spectrum:D65'?)"),
            std::string::npos);
  EXPECT_NE(error_of(with(R"("D65")")).find("expected a color ([r, g, b]) or a spectrum"), std::string::npos);
  EXPECT_NE(error_of(with("[[400, 1], [390, 0.5]]")).find("wavelengths must increase: 390 after 400" + at + "[1][0]"),
            std::string::npos);
  EXPECT_NE(error_of(with("[[400, 1], [500]]")).find("expected a pair [nm, value], found an array of 1" + at + "[1]"),
            std::string::npos);
  EXPECT_NE(error_of(with("[[400, 1], 5]")).find("expected a pair [nm, value], found a number" + at + "[1]"),
            std::string::npos);
  EXPECT_NE(error_of(with("[[-4, 1]]")).find("a wavelength in nm must be in (0, 100000], found -4"), std::string::npos);
  EXPECT_NE(error_of(with(R"([[400, "x"]])")).find("expected a number, found a string" + at + "[0][1]"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"color": "spectrum", "objects": []})").find(R"(must be "rgb" or "spectral")"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"background": "spectrum:D65", "objects": []})").find("at background"), std::string::npos);
}

TEST(Spectral, MissingTablesAreNamedWithThePackage) {
  setenv("GLINT_COLORD_DIR", "/nonexistent-colord", 1);
  const std::string e = error_of(R"({"color": "spectral", "objects": []})");
  EXPECT_NE(e.find("spectral color needs the CIE tables: /nonexistent-colord/cmf/CIE1931-2deg-XYZ.cmf: cannot open "
                   "the CIE table (spectral color reads Debian's colord-data"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("at color"), std::string::npos) << e;
  const std::string n = error_of(R"({"objects": [{"sphere": {}, "material": {"diffuse": "spectrum:TCS01"}}]})");
  EXPECT_NE(n.find("cannot read spectrum:TCS01: /nonexistent-colord/"), std::string::npos) << n;
  unsetenv("GLINT_COLORD_DIR");
}

TEST(Spectral, DamagedTableFilesAreErrorsWithTheLine) {
  using spectral_io::parse_spectral_file;
  const auto error = [](const std::string& text) {
    try {
      parse_spectral_file(text, "t.sp");
    } catch (const InputError& e) {
      return e.describe();
    }
    return std::string("no error");
  };
  const std::string head = "SPECTRAL_START_NM 400\nSPECTRAL_END_NM 700\nSPECTRAL_BANDS 3\n";
  EXPECT_EQ(error(head + "BEGIN_DATA\n1 2\nEND_DATA\n"), "t.sp:5:1: expected 3 values (SPECTRAL_BANDS), found 2");
  EXPECT_EQ(error(head + "BEGIN_DATA\n1 2 x\nEND_DATA\n"), "t.sp:5:1: 'x' is not a number");
  EXPECT_EQ(error(head + "BEGIN_DATA\n1 2 3\n"), "t.sp:6:1: a data block without END_DATA");
  EXPECT_EQ(error("BEGIN_DATA\n"), "t.sp:1:1: BEGIN_DATA before SPECTRAL_START_NM, SPECTRAL_END_NM and SPECTRAL_BANDS");
  EXPECT_EQ(error(head), "t.sp:4:1: no data (BEGIN_DATA ... END_DATA)");
  EXPECT_EQ(error(std::string("SPECTRAL\0x", 10)), "t.sp:1:1: a NUL byte: not a CGATS text file");
  EXPECT_EQ(error("SPECTRAL_START_NM 700\nSPECTRAL_END_NM 400\nSPECTRAL_BANDS 2\nBEGIN_DATA\n1 2\nEND_DATA\n"),
            "t.sp:7:1: SPECTRAL_START_NM and SPECTRAL_END_NM must be positive and increasing");
  EXPECT_EQ(error(head + "BEGIN_DATA\n1 2 3\nEND_DATA\nSPECTRAL_BANDS 2\nBEGIN_DATA\n1 2\nEND_DATA\n"),
            "t.sp:7:1: SPECTRAL_BANDS after the data: every set has one grid");
  EXPECT_EQ(error("SPECTRAL_BANDS 1e9\n"), "t.sp:1:1: SPECTRAL_BANDS must be an integer in [1, 100000]");
  const auto ok = parse_spectral_file(head + "BEGIN_DATA\nS1 1 2 3\nEND_DATA\n", "t.sp");
  ASSERT_EQ(ok.sets.size(), 1u);
  EXPECT_EQ(ok.names[0], "S1");
  EXPECT_FLOAT_EQ(ok.spectrum(0).at(625.0f), 2.5f);
}

TEST(Spectral, SpectrumIsLinearBetweenKnotsAndFlatBeyond) {
  const Spectrum s{{400, 500, 600}, {0.0f, 1.0f, 0.5f}};
  EXPECT_FLOAT_EQ(s.at(300), 0.0f);
  EXPECT_FLOAT_EQ(s.at(450), 0.5f);
  EXPECT_FLOAT_EQ(s.at(550), 0.75f);
  EXPECT_FLOAT_EQ(s.at(900), 0.5f);
  EXPECT_FLOAT_EQ((Spectrum{{500}, {0.3f}}).at(10), 0.3f);
}

TEST(Spectral, TheMetamerismExampleMatchesUnderD65AndNotUnderA) {
  const Scene scene = load_scene(std::filesystem::path(GLINT_SOURCE_DIR) / "examples" / "metamerism.json");
  ASSERT_EQ(scene.objects.size(), 4u);
  const Spectrum first = *scene.objects[0].material.spectra->diffuse,
                 second = *scene.objects[1].material.spectra->diffuse;
  const Vec3 d1 = spectrum_xyz(first, named_spectrum("D65")), d2 = spectrum_xyz(second, named_spectrum("D65"));
  const Vec3 a1 = spectrum_xyz(first, named_spectrum("A")), a2 = spectrum_xyz(second, named_spectrum("A"));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(d1[c], d2[c], 1e-4f) << c;
  EXPECT_GT(glm::length(a1 - a2), 0.02f);
  // In the render: the pair in the top row (D65) alike, the bottom row (A) not.
  const Image img = render(scene);
  const auto mean = [&](float x, float y) {
    // The sphere at (x, y) in the world, projected as the camera does: fovy 40 at distance 7.
    const float scale = static_cast<float>(img.height) / 2.0f / (7.0f * std::tan(glm::radians(20.0f)));
    const int cx = static_cast<int>(float(img.width / 2) + x * scale),
              cy = static_cast<int>(float(img.height / 2) - y * scale);
    Vec3 sum(0.0f);
    int n = 0;
    for (int j = cy - 15; j <= cy + 15; ++j)
      for (int i = cx - 15; i <= cx + 15; ++i, ++n) {
        const std::uint8_t* p = img.pixel(i, j);
        sum += Vec3(p[0], p[1], p[2]);
      }
    return sum / float(n);
  };
  const Vec3 top = mean(-0.72f, 1.05f) - mean(0.72f, 1.05f), bottom = mean(-0.72f, -1.05f) - mean(0.72f, -1.05f);
  EXPECT_LT(glm::length(top), 1.0f) << top.r << " " << top.g << " " << top.b;
  EXPECT_GT(glm::length(bottom), 10.0f) << bottom.r << " " << bottom.g << " " << bottom.b;
  // RGB cannot tell them apart: as RGB colors (their colors under D65) they are one.
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(scene.objects[0].material.diffuse[c], scene.objects[1].material.diffuse[c], 1e-4f) << c;
}

}  // namespace
}  // namespace glint
