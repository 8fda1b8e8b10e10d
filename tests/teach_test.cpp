// The teaching tools: unclamped renders, terms, BRDF lobes, overrides,
// sweeps and comparisons, checked against closed forms and single renders.
#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/teach/lobe.hpp"
#include "glint/teach/sheet.hpp"
#include "glint/teach/sweep.hpp"
#include "glint/teach/terms_sheet.hpp"
#include "glint/terms.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <fstream>

namespace glint {
namespace {

// A sphere and a torus under a directional, a point and a spot light, with
// every term nonzero: emission, global and per-light ambient, diffuse, specular.
const std::string scene_text = R"({
  "width": 96, "height": 72, "background": [0.1, 0.2, 0.3],
  "camera": {"eye": [0, 1, 5], "target": [0, 0, 0]},
  "lightModel": {"ambient": [0.15, 0.1, 0.05], "localViewer": true},
  "lights": [
    {"position": [1, 1, 1, 0], "ambient": [0.05, 0.05, 0.1], "diffuse": [0.5, 0.5, 0.4], "specular": [0.6, 0.6, 0.6]},
    {"position": [-2, 1, 2, 1], "ambient": [0.1, 0.0, 0.0], "diffuse": [0.3, 0.4, 0.8],
     "attenuation": [1, 0.1, 0.02]},
    {"position": [0, 3, 3, 1], "spotDirection": [0, -1, -1], "spotCutoff": 30, "spotExponent": 4,
     "diffuse": [0.25, 0.25, 0.25], "specular": [0.3, 0.3, 0.3]}
  ],
  "objects": [
    {"sphere": {"radius": 0.9, "slices": 24, "stacks": 12},
     "material": {"emission": [0.05, 0.0, 0.02], "ambient": [0.3, 0.3, 0.3], "diffuse": [0.6, 0.3, 0.2],
                  "specular": [0.4, 0.4, 0.4], "shininess": 25},
     "transform": [{"translate": [-1, 0, 0]}]},
    {"torus": {"major": 0.6, "minor": 0.25, "slices": 24, "rings": 12},
     "material": {"ambient": [0.2, 0.4, 0.2], "diffuse": [0.2, 0.5, 0.3], "specular": [0.3, 0.3, 0.3],
                  "shininess": 60},
     "transform": [{"translate": [1.1, 0, 0]}, {"rotate": [60, 1, 0, 0]}]}
  ]
})";

Scene test_scene() { return parse_scene(scene_text, "teach.json"); }

float largest_difference(const FloatImage& a, const FloatImage& b) {
  float d = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) d = std::max(d, std::abs(a.rgb[i] - b.rgb[i]));
  return d;
}

std::size_t differing_bytes(const Image& a, const Image& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) n += a.rgb[i] != b.rgb[i];
  return n;
}

TEST(Unclamped, RoundsToTheRenderWhereNothingClamps) {
  for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(std::string(to_string(s)));
    RenderOptions o;
    o.shading = s;
    const Scene scene = test_scene();
    const FloatImage f = render_unclamped(scene, o);
    ASSERT_EQ(f.width, 96);
    float top = 0;
    for (float v : f.rgb) top = std::max(top, v);
    ASSERT_LT(top, 1.0f) << "the test scene must not clamp";
    EXPECT_EQ(differing_bytes(to_bytes(f), render(scene, o)), 0u);
  }
}

TEST(Unclamped, KeepsValuesAboveOne) {
  Scene scene = test_scene();
  for (SceneLight& l : scene.lights) l.light.diffuse *= 8.0f;
  const FloatImage f = render_unclamped(scene);
  const Image bytes = render(scene);
  float top = 0;
  for (float v : f.rgb) top = std::max(top, v);
  EXPECT_GT(top, 2.0f);
  // Rounded, the unclamped render is still the render: clamping is the only difference.
  EXPECT_EQ(differing_bytes(to_bytes(f), bytes), 0u);
}

TEST(Terms, SumToTheUnclampedRender) {
  for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong})
    for (bool two_sided : {false, true})
      for (bool separate : {false, true}) {
        SCOPED_TRACE(std::string(to_string(s)) + (two_sided ? " two-sided" : "") + (separate ? " separate" : ""));
        Scene scene = test_scene();
        scene.light_model.two_sided = two_sided;
        scene.light_model.separate_specular = separate;
        RenderOptions o;
        o.shading = s;
        const TermRenders t = render_terms(scene, o);
        EXPECT_LT(largest_difference(t.sum, render_unclamped(scene, o)), 2e-6f);
        if (!separate) {
          EXPECT_EQ(differing_bytes(to_bytes(t.sum), t.render), 0u);
        }
        for (std::size_t k = 0; k < all_terms.size(); ++k) {
          float top = 0;
          for (float v : t.terms[k].rgb) top = std::max(top, v);
          EXPECT_GT(top, 0.0f) << to_string(all_terms[k]) << " contributes nothing";
        }
      }
}

TEST(Terms, SplitEveryUsemtlRunsMaterial) {
  const Scene scene =
      load_scene(std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "conformance" / "usemtl-phong.json");
  for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong}) {
    SCOPED_TRACE(to_string(s));
    RenderOptions o;
    o.shading = s;
    const TermRenders t = render_terms(scene, o);
    EXPECT_LT(largest_difference(t.sum, render_unclamped(scene, o)), 2e-6f);
    float top = 0;  // the green run's emission reaches the emission term
    for (float v : t.terms[0].rgb) top = std::max(top, v);
    EXPECT_GT(top, 0.0f);
  }
}

TEST(Terms, MatchTheirClosedForms) {
  // A plane facing an orthographic camera, lit head-on from a directional
  // light: every pixel of it has N = L = V = (0, 0, 1).
  Scene scene;
  scene.width = 32, scene.height = 32;
  scene.camera.orthographic_height = 4.0f;
  scene.light_model.ambient = {0.2f, 0.1f, 0.05f, 1.0f};
  SceneLight light;
  light.light.ambient = {0.1f, 0.2f, 0.3f, 1.0f};
  light.light.diffuse = {0.5f, 0.6f, 0.7f, 1.0f};
  light.light.specular = {0.9f, 0.8f, 0.7f, 1.0f};
  scene.lights = {light};
  Object plane;
  plane.mesh = std::make_shared<const Mesh>(make_plane(1.0f, 1));
  plane.material.emission = {0.01f, 0.02f, 0.03f, 1.0f};
  plane.material.ambient = {0.3f, 0.4f, 0.5f, 1.0f};
  plane.material.diffuse = {0.5f, 0.4f, 0.3f, 1.0f};
  plane.material.specular = {0.2f, 0.3f, 0.4f, 1.0f};
  plane.material.shininess = 30;
  plane.back_material = plane.material;
  scene.objects = {plane};
  const TermRenders t = render_terms(scene);
  const Material& m = plane.material;
  const Vec3 expected[5] = {Vec3(m.emission), Vec3(m.ambient) * Vec3(scene.light_model.ambient),
                            Vec3(m.ambient) * Vec3(light.light.ambient),
                            Vec3(m.diffuse) * Vec3(light.light.diffuse),     // N.L = 1
                            Vec3(m.specular) * Vec3(light.light.specular)};  // N.H = 1
  for (std::size_t k = 0; k < all_terms.size(); ++k) {
    SCOPED_TRACE(std::string(to_string(all_terms[k])));
    const float* center = t.terms[k].pixel(16, 16);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(center[c], expected[k][c], 1e-6f);
    const float* corner = t.terms[k].pixel(0, 0);  // off the plane: nothing drawn
    for (int c = 0; c < 3; ++c) EXPECT_EQ(corner[c], 0.0f);
  }
  EXPECT_EQ(t.sum.pixel(0, 0)[0], scene.background.r);
}

TEST(Lobe, MatchesTheClosedForms) {
  for (float theta_in : {0.0f, 30.0f, 60.0f})
    for (float theta_out = -89.0f; theta_out <= 89.0f; theta_out += 7.0f) {
      const float kd = 0.4f, ks = 0.6f, ns = 12.0f;
      const Lobe phong{IlluminationModel::phong, kd, ks, ns, theta_in};
      const Lobe blinn{IlluminationModel::blinn_phong, kd, ks, ns, theta_in};
      const float diffuse = kd * std::cos(glm::radians(theta_in));
      // R.V = cos(theta_out - theta_in); N.H = cos((theta_out - theta_in) / 2) in the plane.
      const float rv = std::max(0.0f, std::cos(glm::radians(theta_out - theta_in)));
      const float nh = std::cos(glm::radians((theta_out - theta_in) / 2));
      EXPECT_NEAR(lobe_value(phong, theta_out), diffuse + ks * std::pow(rv, ns), 2e-5f) << theta_in << " " << theta_out;
      EXPECT_NEAR(lobe_value(blinn, theta_out), diffuse + ks * std::pow(nh, ns), 2e-5f) << theta_in << " " << theta_out;
    }
}

TEST(Lobe, PeaksAtTheMirrorDirection) {
  for (IlluminationModel model : {IlluminationModel::phong, IlluminationModel::blinn_phong})
    for (float theta_in : {10.0f, 45.0f, 70.0f})
      for (float ns : {2.0f, 20.0f, 200.0f}) {
        const Lobe lobe{model, 0.3f, 0.7f, ns, theta_in};
        // The largest f_r over a fine grid of the plane of incidence.
        float best = -1, at = 0;
        for (int k = 0; k <= 18000; ++k) {
          const float theta_out = -90.0f + 0.01f * static_cast<float>(k);
          if (const float v = lobe_value(lobe, theta_out); v > best) best = v, at = theta_out;
        }
        EXPECT_NEAR(at, theta_in, 0.3f) << to_string(model) << " ns " << ns;
        // Phong: R = mirror of w_in. Blinn-Phong: H = normalize(w_in + w_out) = N there.
        const Vec3 w_in = lobe_w_in(lobe), w_out = lobe_w_out(theta_in);
        if (model == IlluminationModel::blinn_phong) {
          EXPECT_NEAR(glm::dot(glm::normalize(w_in + w_out), Vec3(0, 1, 0)), 1.0f, 1e-6f);
        } else {
          EXPECT_NEAR(glm::dot(2.0f * glm::dot(w_in, Vec3(0, 1, 0)) * Vec3(0, 1, 0) - w_in, w_out), 1.0f, 1e-6f);
        }
        // Out of the plane of incidence nothing is larger.
        for (float tilt : {5.0f, 20.0f}) {
          const float a = glm::radians(theta_in), t = glm::radians(tilt);
          const Vec3 off(std::sin(a) * std::cos(t), std::cos(a) * std::cos(t), std::sin(t));
          EXPECT_LT(lobe_value(lobe, glm::normalize(off)), best);
        }
      }
}

// lobe_peak finds the mirror direction of the test above, on its own grid
// (0.025 degrees), and reports the value there.
TEST(Lobe, PeakSearchFindsTheMirrorDirection) {
  for (IlluminationModel model : {IlluminationModel::phong, IlluminationModel::blinn_phong})
    for (float theta_in : {10.0f, 45.0f, 70.0f}) {
      const Lobe lobe{model, 0.3f, 0.7f, 20.0f, theta_in};
      const LobePeak peak = lobe_peak(lobe);
      EXPECT_NEAR(peak.theta_out, theta_in, 0.3f) << to_string(model);
      EXPECT_NEAR(peak.value, lobe_value(lobe, peak.theta_out), 1e-5f * peak.value);
      EXPECT_GE(peak.value, lobe_value(lobe, theta_in));
      EXPECT_FALSE(peak.flat);
    }
  // Lambert's lobe, and any with n_s 0, is the same in every direction: it
  // has no peak.
  for (const Lobe& l : {Lobe{IlluminationModel::lambert, 0.5f, 0.0f, 1.0f, 30.0f},
                        Lobe{IlluminationModel::blinn_phong, 0.5f, 0.5f, 0.0f, 45.0f},
                        Lobe{IlluminationModel::phong, 0.5f, 0.5f, 0.0f, 10.0f}}) {
    const LobePeak flat = lobe_peak(l, 10);
    EXPECT_TRUE(flat.flat);
    EXPECT_EQ(flat.theta_out, 0.0f);
    EXPECT_EQ(flat.value, lobe_value(l, 0.0f));
    EXPECT_GT(flat.value, 0.0f);
  }
  // At normal incidence the peak is N itself, +0 (a flat top of equal
  // floats around it is one peak, not its first point).
  for (float ns : {1.0f, 10.0f, 100.0f}) {
    const LobePeak at_n = lobe_peak(Lobe{IlluminationModel::blinn_phong, 0.5f, 1.0f, ns, 0.0f});
    EXPECT_NEAR(at_n.theta_out, 0.0f, 0.05f) << ns;
    EXPECT_FALSE(std::signbit(std::round(at_n.theta_out * 10.0f) / 10.0f + 0.0f)) << ns;
  }
}

// No two labels of a BRDF plot overlap, whatever the lobes: the lecture's
// and the issue's cases (w_in along N, two angles, a ring at the plot's
// edge beside "f_r"), at the default size and small.
TEST(Lobe, PlotLabelsNeverOverlap) {
  std::vector<std::vector<Lobe>> cases;
  std::vector<Lobe> grid;
  for (float ks : {0.5f, 1.0f})
    for (float ns : {1.0f, 10.0f, 100.0f})
      for (float t : {0.0f, 60.0f}) grid.push_back({IlluminationModel::blinn_phong, 0.5f, ks, ns, t});
  cases.push_back(grid);
  cases.push_back({{IlluminationModel::phong, 0.5f, 0.5f, 10.0f, 0.0f}});
  cases.push_back({{IlluminationModel::blinn_phong, 0.5f, 1.0f, 1.0f, 0.0f}});
  cases.push_back({{IlluminationModel::lambert, 1.0f, 0.0f, 1.0f, 85.0f}, {IlluminationModel::phong, 0.2f, 0.8f, 5.0f, 5.0f}});
  for (const auto& lobes : cases)
    for (const auto& [w, h] : {std::pair{900, 460}, std::pair{600, 320}, std::pair{1600, 900}}) {
      const std::vector<PlotLabel> labels = lobe_plot_labels(lobes, w, h);
      ASSERT_GE(labels.size(), 10u);
      for (std::size_t i = 0; i < labels.size(); ++i) {
        const PlotLabel& a = labels[i];
        EXPECT_LT(a.x0, a.x1);
        for (std::size_t j = i + 1; j < labels.size(); ++j) {
          const PlotLabel& b = labels[j];
          EXPECT_FALSE(a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1)
              << "'" << a.text << "' and '" << b.text << "' overlap in a " << w << "x" << h << " plot of "
              << lobes.size() << " lobes";
        }
      }
    }
}

// The sheet's boost: the largest power of two up to 64 keeping a term at or
// below 1; and the sheet holds each term, then the sum, labelled.
TEST(TermsSheet, BoostsFaintTermsByPowersOfTwo) {
  EXPECT_EQ(term_boost(0.0f), 1);
  EXPECT_EQ(term_boost(0.9f), 1);
  EXPECT_EQ(term_boost(0.5f), 2);
  EXPECT_EQ(term_boost(0.3f), 2);
  EXPECT_EQ(term_boost(0.2f), 4);
  EXPECT_EQ(term_boost(1.0f / 64.0f), 64);
  EXPECT_EQ(term_boost(1e-6f), 64);
  EXPECT_EQ(term_boost(2.0f), 1);

  const Scene scene = test_scene();
  const TermRenders t = render_terms(scene);
  for (bool boost : {false, true}) {
    const TermsSheet sheet = terms_sheet(t, boost);
    ASSERT_EQ(sheet.sheet.cells.size(), all_terms.size() + 1);
    for (std::size_t k = 0; k < all_terms.size(); ++k) {
      float top = 0;
      for (std::size_t i = 0; i < t.terms[k].rgb.size(); ++i) top = std::max(top, t.terms[k].rgb[i]);
      EXPECT_EQ(std::max({sheet.largest[k][0], sheet.largest[k][1], sheet.largest[k][2]}), top);
      EXPECT_EQ(sheet.boost[k], boost ? term_boost(top) : 1);
      const std::string& label = sheet.sheet.cells[k].label;
      EXPECT_EQ(label.rfind(std::string(to_string(all_terms[k])), 0), 0u) << label;
      EXPECT_NE(label.find(term_formula(all_terms[k])), std::string::npos) << label;
      EXPECT_EQ(label.find("×") != std::string::npos, sheet.boost[k] > 1) << label;
      if (sheet.boost[k] == 1) {
        EXPECT_EQ(sheet.sheet.cells[k].image.rgb, t.images[k].rgb);
      }
    }
    EXPECT_EQ(sheet.sum.rgb, to_bytes(t.sum).rgb);
    EXPECT_EQ(sheet.clamped, differing_bytes(sheet.sum, t.render));
  }
}

TEST(Lobe, MeshIsTheLobe) {
  const Lobe lobe{IlluminationModel::phong, 0.2f, 0.8f, 40.0f, 35.0f};
  const Mesh mesh = lobe_mesh(lobe, 90, 180);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  float far = 0;
  Vec3 peak(0.0f);
  double outward = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 p = mesh.positions[v];
    const float r = glm::length(p);
    if (r > 0) {
      EXPECT_NEAR(r, lobe_value(lobe, p / r), 1e-5f);
    }
    if (r > far) far = r, peak = p / r;
    outward += glm::dot(p, mesh.normals[v]);
  }
  EXPECT_GT(outward, 0.0);
  EXPECT_GT(glm::dot(peak, lobe_w_out(35.0f)), std::cos(glm::radians(1.5f)));  // within the grid's spacing
}

TEST(Lobe, PlotsAsSvgAndPng) {
  const auto dir = std::filesystem::temp_directory_path() / ("glint_lobe_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<Lobe> lobes{{IlluminationModel::phong, 0.5f, 0.5f, 10.0f, 45.0f},
                                {IlluminationModel::blinn_phong, 0.5f, 0.5f, 10.0f, 45.0f}};
  write_lobe_plot(lobes, dir / "lobe.svg");
  std::ifstream in(dir / "lobe.svg");
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<path"), std::string::npos);
  EXPECT_EQ(svg.find("<image"), std::string::npos) << "the SVG must be vector, not an embedded bitmap";
  write_lobe_plot(lobes, dir / "lobe.png", 640, 400);
  const Image png = read_png(dir / "lobe.png");
  EXPECT_EQ(png.width, 640);
  EXPECT_EQ(png.height, 400);
  // Anti-aliased: colors between the curve's and the paper's.
  std::size_t grays = 0;
  for (std::size_t i = 0; i < png.rgb.size(); i += 3) grays += png.rgb[i] > 40 && png.rgb[i] < 215;
  EXPECT_GT(grays, 500u);
  EXPECT_THROW(write_lobe_plot(lobes, dir / "lobe.jpg"), InputError);
  EXPECT_EQ(lobe_label(lobes[0], lobes), "Phong");
  std::filesystem::remove_all(dir);
}

TEST(Override, IsTheSceneWithThatValue) {
  const SceneOverride o[] = {{"objects[0].material.shininess", "77"},
                             {"lights[1].diffuse", "[0.9, 0.1, 0.2]"},
                             {"model", "phong"},
                             {"camera.fovy", "30"}};
  const Scene s = parse_scene(scene_text, "teach.json", o);
  EXPECT_EQ(s.objects[0].material.shininess, 77.0f);
  EXPECT_EQ(s.lights[1].light.diffuse, Color(0.9f, 0.1f, 0.2f, 1.0f));
  EXPECT_EQ(s.model, IlluminationModel::phong);
  EXPECT_EQ(s.camera.fovy, 30.0f);
  // A key the file lacks is created, objects on the way too.
  const SceneOverride created[] = {{"lightModel.twoSided", "true"}, {"lights[0].spotCutoff", "40"}};
  const Scene c = parse_scene(R"({"lights": [{}], "objects": [{"sphere": {}}]})", "x.json", created);
  EXPECT_TRUE(c.light_model.two_sided);
  EXPECT_EQ(c.lights[0].light.spot_cutoff, 40.0f);
}

TEST(Override, BadPathsNameThemselves) {
  auto error_of = [](const std::string& path, const std::string& value) {
    const SceneOverride o[] = {{path, value}};
    try {
      parse_scene(scene_text, "teach.json", o);
    } catch (const InputError& e) {
      return e.describe();
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("objects[5].material", "1").find("at objects[5]"), std::string::npos);
  EXPECT_NE(error_of("width.x", "1").find("at width"), std::string::npos);
  EXPECT_NE(error_of("objects.x", "1").find("not an object"), std::string::npos);
  EXPECT_NE(error_of("objects[x]", "1").find("not a JSON path"), std::string::npos);
  EXPECT_NE(error_of("objects[0]material", "1").find("not a JSON path"), std::string::npos);
  EXPECT_NE(error_of("objects[0].material.shininess", "shiny").find("at objects[0].material.shininess"),
            std::string::npos);
  EXPECT_NE(error_of("lights[0].spotCutof", "30").find("spotCutoff"), std::string::npos);  // did you mean
  EXPECT_NE(error_of("lights[2].spotCutoff", "120").find("at lights[2].spotCutoff"), std::string::npos);
  EXPECT_THROW(parse_override("no-equals-sign"), InputError);
  EXPECT_EQ(parse_override("a.b=x=y").value, "x=y");
}

TEST(Sweep, ValuesSplitOutsideBrackets) {
  const Vary v = parse_vary("objects[0].material.diffuse=[1,0,0],[0,1,0],\"a,b\"");
  EXPECT_EQ(v.path, "objects[0].material.diffuse");
  ASSERT_EQ(v.values.size(), 3u);
  EXPECT_EQ(v.values[0], "[1,0,0]");
  EXPECT_EQ(v.values[1], "[0,1,0]");
  EXPECT_EQ(v.values[2], "\"a,b\"");
  EXPECT_THROW(parse_vary("x=1,,2"), InputError);
  EXPECT_THROW(parse_vary("x=[1,2"), InputError);
  EXPECT_THROW(parse_vary("=1,2"), InputError);
  // Keys in lock step, and a label.
  const Vary both = parse_vary("lights[0].diffuse+lights[0].specular=[1,1,1],[2,2,2]");
  EXPECT_EQ(both.path, "lights[0].diffuse");
  EXPECT_EQ(both.with, std::vector<std::string>{"lights[0].specular"});
  EXPECT_EQ(both.values, (std::vector<std::string>{"[1,1,1]", "[2,2,2]"}));
  EXPECT_EQ(vary_label(both), "diffuse+specular");
  const Vary named = parse_vary("I_L:lights[0].diffuse+lights[0].specular=0.5,1");
  EXPECT_EQ(named.label, "I_L");
  EXPECT_EQ(vary_label(named), "I_L");
  EXPECT_THROW(parse_vary("a++b=1"), InputError);
  EXPECT_THROW(parse_vary(":a=1"), InputError);
}

TEST(Sweep, EachCellIsTheSingleRender) {
  const std::vector<Vary> varies{{"objects[0].material.shininess", {"5", "40", "200"}}, {"shading", {"flat", "phong"}}};
  const SceneOverride fixed[] = {{"lights[2].spotCutoff", "45"}};
  int calls = 0;
  RenderOptions options;
  options.threads = 2;
  const SweepResult r = sweep(scene_text, "teach.json", varies, fixed, options, [&](int, int) { ++calls; });
  ASSERT_EQ(r.columns, 3);
  ASSERT_EQ(r.rows, 2);
  ASSERT_EQ(r.cells.size(), 6u);
  EXPECT_EQ(calls, 6);
  std::vector<SheetRect> rects;
  const Image sheet = draw_sheet(r.sheet, &rects);
  ASSERT_EQ(rects.size(), 6u);
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col) {
      const SweepCell& cell = r.cells[static_cast<std::size_t>(row * 3 + col)];
      SCOPED_TRACE(cell.overrides.back().value + " " + cell.overrides[1].value);
      ASSERT_EQ(cell.overrides.size(), 3u);
      EXPECT_EQ(cell.overrides[1].value, varies[0].values[static_cast<std::size_t>(col)]);
      EXPECT_EQ(cell.overrides[2].value, varies[1].values[static_cast<std::size_t>(row)]);
      // The single render with those values, as -D would give it.
      const Image single = render(parse_scene(scene_text, "teach.json", cell.overrides));
      EXPECT_EQ(differing_bytes(cell.image, single), 0u);
      EXPECT_EQ(differing_bytes(crop(sheet, rects[static_cast<std::size_t>(row * 3 + col)]), single), 0u);
    }
  EXPECT_EQ(r.sheet.column_labels[1], "shininess 40");
  EXPECT_EQ(r.sheet.row_labels[1], "shading phong");
  // Different values give different pictures.
  EXPECT_GT(differing_bytes(r.cells[0].image, r.cells[2].image), 0u);
}

TEST(Sweep, BadValuesFailBeforeRendering) {
  int rendered = 0;
  const std::vector<Vary> varies{{"objects[0].material.shininess", {"5", "-1"}}};
  try {
    sweep(scene_text, "teach.json", varies, {}, {}, [&](int, int) { ++rendered; });
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.describe().find("objects[0].material.shininess"), std::string::npos) << e.describe();
  }
  EXPECT_EQ(rendered, 0);
  const std::vector<Vary> missing{{"objects[9].material.shininess", {"5"}}};
  EXPECT_THROW(sweep(scene_text, "teach.json", missing, {}, {}), InputError);
}

TEST(Compare, DifferencesAreExact) {
  const Scene scene = test_scene();
  const Comparison c = compare(scene, CompareBy::shading, {});
  ASSERT_EQ(c.renders.size(), 3u);
  ASSERT_EQ(c.differences.size(), 2u);
  EXPECT_EQ(c.names[0], "flat");
  RenderOptions flat;
  flat.shading = Shading::flat;
  EXPECT_EQ(differing_bytes(c.renders[0], render(scene, flat)), 0u);
  const Difference& d = c.differences[0];
  EXPECT_GT(d.max, 0);
  // The largest power of two up to 64 that keeps the largest difference in range.
  EXPECT_LE(d.max * d.amplify, 255);
  EXPECT_TRUE(d.amplify == 64 || d.max * d.amplify * 2 > 255) << d.amplify;
  EXPECT_EQ(d.amplify & (d.amplify - 1), 0);
  for (std::size_t i = 0; i < d.image.rgb.size(); ++i)
    ASSERT_EQ(d.image.rgb[i], std::abs(int(c.renders[0].rgb[i]) - int(c.renders[2].rgb[i])) * d.amplify);
  const Difference same = difference(c.renders[1], c.renders[1]);
  EXPECT_EQ(same.max, 0);
  EXPECT_EQ(same.pixels, 0u);
  const Comparison m = compare(scene, CompareBy::model, {});
  EXPECT_EQ(m.names[0], "blinn-phong");
  EXPECT_EQ(m.names[1], "phong");
  EXPECT_GT(m.differences[0].pixels, 0u);
}

// Keys varied in lock step: each cell is the scene with every key set to
// the cell's value, and the sheet labels them by their short names.
TEST(Sweep, KeysInLockStepTakeTheSameValue) {
  const std::vector<Vary> varies{parse_vary("lights[0].diffuse+lights[0].specular=[0.2,0.2,0.2],[1,1,1]")};
  RenderOptions options;
  options.width = 64;
  const SweepResult r = sweep(scene_text, "teach.json", varies, {}, options);
  ASSERT_EQ(r.cells.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const std::string v = varies[0].values[c];
    const SceneOverride both[] = {{"lights[0].diffuse", v}, {"lights[0].specular", v}};
    EXPECT_EQ(r.cells[c].image.rgb, render(parse_scene(scene_text, "teach.json", both), options).rgb) << v;
  }
  EXPECT_NE(r.cells[0].image.rgb, r.cells[1].image.rgb);
  EXPECT_EQ(r.sheet.column_labels[1], "diffuse+specular [1,1,1]");
}

}  // namespace
}  // namespace glint
