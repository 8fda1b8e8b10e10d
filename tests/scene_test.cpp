// Scene files: defaults, every key, and the errors for bad input.
#include "glint/presets.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"

#include "scratch.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace glint {
namespace {

const std::filesystem::path dir = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "conformance" / "x.json";

Scene parse(const std::string& text) { return parse_scene(text, dir); }

// The error a scene gives, as the CLI would print it after "glint: error: ".
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.describe();
  }
  return "no error";
}

const std::string sphere = R"("objects": [{"mesh": "meshes/sphere.obj"}])";

TEST(Scene, DefaultsAreOpenGLs) {
  const Scene s = parse("{" + sphere + "}");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(s.model, IlluminationModel::blinn_phong);
  EXPECT_EQ(s.shading, Shading::phong);
  EXPECT_EQ(s.camera.eye, Vec3(0, 0, 5));
  EXPECT_EQ(s.camera.fovy, 45.0f);
  EXPECT_EQ(s.light_model.ambient, Color(0.2f, 0.2f, 0.2f, 1.0f));
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].material.diffuse, Color(0.8f, 0.8f, 0.8f, 1.0f));
  EXPECT_EQ(s.objects[0].material.specular, Color(0.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(s.objects[0].back_material.diffuse, s.objects[0].material.diffuse);
  EXPECT_TRUE(s.lights.empty());
}

TEST(Scene, ReadsEveryKey) {
  const Scene s = parse(R"({
    "width": 10, "height": 20, "background": [0.1, 0.2, 0.3, 0.4],
    "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "fovy": 30, "near": 0.5, "far": 50,
               "orthographic": {"height": 3}},
    "model": "phong", "shading": "flat",
    "lightModel": {"ambient": [0, 0, 0], "localViewer": true, "twoSided": true, "separateSpecular": true},
    "lights": [{"position": [1, 2, 3], "space": "eye", "ambient": [0.1, 0.1, 0.1], "diffuse": [0.5, 0.5, 0.5],
                "specular": [0.2, 0.2, 0.2], "attenuation": [1, 0.5, 0.25], "spotDirection": [0, -1, 0],
                "spotCutoff": 45, "spotExponent": 3, "enabled": false}],
    "materials": {"m": {"emission": [0.1, 0, 0], "ambient": [0, 0.1, 0], "diffuse": [0, 0, 0.5, 0.5],
                        "specular": [1, 1, 1], "shininess": 500}},
    "objects": [{"mesh": "meshes/sphere.obj", "material": "m", "backMaterial": {"diffuse": [1, 0, 0]},
                 "transform": [{"translate": [1, 0, 0]}, {"rotate": [90, 0, 0, 1]}, {"scale": [2, 2, 2]},
                               {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]}]})");
  EXPECT_EQ(s.width, 10);
  EXPECT_EQ(s.background.a, 0.4f);
  EXPECT_EQ(*s.camera.orthographic_height, 3.0f);
  EXPECT_EQ(s.model, IlluminationModel::phong);
  EXPECT_EQ(s.shading, Shading::flat);
  EXPECT_TRUE(s.light_model.separate_specular);
  const Light& l = s.lights[0].light;
  EXPECT_EQ(s.lights[0].space, LightSpace::eye);
  EXPECT_EQ(l.position, Vec4(1, 2, 3, 1));  // [x,y,z] means w = 1
  EXPECT_EQ(l.quadratic_attenuation, 0.25f);
  EXPECT_EQ(l.spot_cutoff, 45.0f);
  EXPECT_FALSE(l.enabled);
  EXPECT_EQ(s.objects[0].material.shininess, 500.0f);
  EXPECT_EQ(s.objects[0].back_material.diffuse, Color(1, 0, 0, 1));
  ASSERT_EQ(s.objects[0].transform.size(), 4u);
  EXPECT_EQ(s.objects[0].transform[1].kind, TransformStep::Kind::rotate);
}

TEST(Scene, SyntaxErrorsGiveLineAndColumn) {
  const std::string e = error_of("{\n  \"width\": 10,\n  \"height\": ,\n}");
  EXPECT_NE(e.find("x.json:3:13: invalid JSON"), std::string::npos) << e;
}

TEST(Scene, NumbersTooLargeForADoubleAreErrorsWithTheirPlace) {
  const std::string e = error_of("{\n  \"width\": 1e999, \"objects\": []}");
  EXPECT_NE(e.find("x.json:2:12: invalid JSON: number overflow parsing '1e999'"), std::string::npos) << e;
}

TEST(Scene, UnknownKeysSuggestTheNearestOne) {
  const std::string e = error_of(R"({"materials": {"m": {"shinyness": 3}}, )" + sphere + "}");
  EXPECT_NE(e.find("unknown key 'shinyness' (did you mean 'shininess'?) at materials.m.shinyness"), std::string::npos)
      << e;
  EXPECT_NE(error_of(R"({"lights": [{"positon": [1,2,3]}], )" + sphere + "}").find("did you mean 'position'"),
            std::string::npos);
}

struct BadCase {
  const char* json;   // inserted before the objects
  const char* path;   // expected JSON path
  const char* words;  // expected part of the message
};

TEST(Scene, UsemtlRunsGetTheirMaterialsUnlessTheObjectNamesOne) {
  const Scene s = parse(R"({"objects": [{"mesh": "meshes/materials.obj"},
    {"mesh": "meshes/materials.obj", "backMaterial": {"diffuse": [1, 1, 0]}},
    {"mesh": "meshes/materials.obj", "material": {"diffuse": [0, 1, 1]}}]})");
  const Mesh& mesh = *s.objects[0].mesh;
  ASSERT_EQ(mesh.runs.size(), 9u);
  ASSERT_EQ(s.objects[0].run_materials.size(), 9u);
  EXPECT_EQ(s.objects[0].material_of(0, false).diffuse, Color(0.8f, 0.1f, 0.1f, 1.0f));  // red
  EXPECT_EQ(s.objects[0].material_of(2, false).diffuse, Color(0.1f, 0.2f, 0.8f, 1.0f));  // blue
  EXPECT_EQ(s.objects[0].material_of(4, false).diffuse, Material{}.diffuse);             // in no library: GL's default
  EXPECT_EQ(s.objects[0].material_of(2, true).diffuse, s.objects[0].material_of(2, false).diffuse);
  EXPECT_EQ(s.objects[1].material_of(2, true).diffuse, Color(1, 1, 0, 1));  // backMaterial for every run's back
  EXPECT_EQ(s.objects[1].material_of(2, false).diffuse, Color(0.1f, 0.2f, 0.8f, 1.0f));
  EXPECT_TRUE(s.objects[2].run_materials.empty());  // the object's material over all of them
  EXPECT_EQ(s.objects[2].material_of(5, false).diffuse, Color(0, 1, 1, 1));
}

TEST(Scene, EveryBadValueNamesItsPath) {
  const BadCase cases[] = {
      {R"("width": 0,)", "at width", "must be in [1"},
      {R"("width": 2.5,)", "at width", "expected an integer"},
      {R"("height": "tall",)", "at height", "expected an integer"},
      {R"("background": [1, 2],)", "at background", "expected 3 or 4 numbers"},
      {R"("background": [1, "x", 2],)", "at background[1]", "expected a number"},
      {R"("model": "blinn",)", "at model", "unknown model"},
      {R"("shading": "goraud",)", "at shading", "did you mean 'gouraud'"},
      {R"("camera": {"fovy": 180},)", "at camera.fovy", "(0, 180)"},
      {R"("camera": {"near": 0},)", "at camera.near", "must be > 0"},
      {R"("camera": {"near": 5, "far": 1},)", "at camera.far", "greater than near"},
      {R"("camera": {"eye": [0, 0, 0]},)", "at camera.target", "must differ from eye"},
      {R"("camera": {"up": [0, 0, 2]},)", "at camera.up", "parallel"},
      {R"("camera": {"orthographic": {"height": -1}},)", "at camera.orthographic.height", "must be > 0"},
      {R"("lightModel": {"twoSided": 1},)", "at lightModel.twoSided", "expected true or false"},
      {R"("lights": {},)", "at lights", "expected an array"},
      {R"("lights": [{"position": [1, 2]}],)", "at lights[0].position", "3 or 4 numbers"},
      {R"("lights": [{}, {"spotCutoff": 95}],)", "at lights[1].spotCutoff", "[0, 90] or exactly 180"},
      {R"("lights": [{"spotExponent": -1}],)", "at lights[0].spotExponent", "must be >= 0"},
      {R"("lights": [{"attenuation": [0, 0, 0]}],)", "at lights[0].attenuation", "all zero"},
      {R"("lights": [{"attenuation": [1, -1, 0]}],)", "at lights[0].attenuation[1]", "must be >= 0"},
      {R"("lights": [{"space": "camera"}],)", "at lights[0].space", "\"world\" or \"eye\""},
      {R"("materials": {"m": {"shininess": -2}},)", "at materials.m.shininess", "must be >= 0"},
      {R"("materials": {"m": {"diffuse": "red"}},)", "at materials.m.diffuse",
       "expected a color ([r, g, b]) or a spectrum"},
  };
  for (const BadCase& c : cases) {
    const std::string e = error_of(std::string("{") + c.json + sphere + "}");
    EXPECT_NE(e.find(c.path), std::string::npos) << c.json << " -> " << e;
    EXPECT_NE(e.find(c.words), std::string::npos) << c.json << " -> " << e;
    EXPECT_NE(e.find("x.json: "), std::string::npos) << e;
  }
}

TEST(Scene, ObjectErrors) {
  EXPECT_NE(error_of("{}").find("missing key 'objects'"), std::string::npos);
  EXPECT_NE(
      error_of(R"({"objects": [{}]})")
          .find("missing key 'mesh' (path of an OBJ file) or a generated shape (sphere, cube, plane, cylinder, cone, "
                "torus, teapot, revolve) at objects[0]"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"mesh": "nope.obj"}]})").find("cannot open mesh file"), std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"mesh": "meshes/sphere.obj", "material": "gold"}]})")
                .find("no material named 'gold' in materials at objects[0].material"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"materials": {"gold": {}}, "objects": [{"mesh": "meshes/sphere.obj", "material": "glod"}]})")
                .find("did you mean 'gold'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"mesh": "meshes/sphere.obj", "transform": [{"rotate": [1, 0, 0, 0]}]}]})")
                .find("axis must not be zero at objects[0].transform[0].rotate"),
            std::string::npos);
  EXPECT_NE(
      error_of(
          R"({"objects": [{"mesh": "meshes/sphere.obj", "transform": [{"translate": [1, 0, 0], "scale": [1, 1, 1]}]}]})")
          .find("exactly one of"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"mesh": "meshes/sphere.obj", "transform": [{"matrix": [1, 2, 3]}]}]})")
                .find("expected 16 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected an object"), std::string::npos);
}

TEST(Scene, GeneratedShapes) {
  const Scene s = parse(R"({"objects": [{"sphere": {"radius": 2, "slices": 8, "stacks": 4}}, {"cube": {}},
    {"plane": {"size": 3, "subdivisions": 2}}, {"cylinder": {"caps": false}}, {"cone": {"slices": 5}},
    {"torus": {"major": 2, "minor": 0.5, "slices": 6, "rings": 4}}]})");
  ASSERT_EQ(s.objects.size(), 6u);
  EXPECT_EQ(s.objects[0].mesh->triangle_count(), 2u * 8 * 4);
  EXPECT_EQ(s.objects[1].mesh->triangle_count(), 12u);
  EXPECT_EQ(s.objects[2].mesh->triangle_count(), 8u);
  EXPECT_EQ(s.objects[3].mesh->triangle_count(), 2u * 32);  // no caps
  EXPECT_EQ(s.objects[4].mesh->triangle_count(), 2u * 5 + 5);
  EXPECT_EQ(s.objects[5].mesh->triangle_count(), 2u * 6 * 4);
  EXPECT_NE(error_of(R"({"objects": [{"sphere": {"radius": -1}}]})")
                .find("must be > 0, found -1 at objects[0].sphere.radius"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"torus": {"slices": 2}}]})").find("at objects[0].torus.slices"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"cube": {"sixe": 1}}]})").find("did you mean 'size'"), std::string::npos);
  const Scene t = parse(R"({"objects": [{"teapot": {"subdivisions": 3}}, {"teapot": {}}]})");
  EXPECT_EQ(t.objects[0].mesh->positions.size(), 32u * 4 * 4);
  EXPECT_EQ(t.objects[1].mesh->positions.size(), 32u * 9 * 9);  // 8 subdivisions by default
  EXPECT_NE(error_of(R"({"objects": [{"teapot": {"subdivisions": 0}}]})").find("at objects[0].teapot.subdivisions"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"teapot": {"size": 2}}]})").find("unknown key 'size'"), std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"cube": {}, "sphere": {}}]})").find("has both"), std::string::npos);
  const Scene v = parse(R"({"objects": [{"revolve": {"curve": "bezier", "profile": [[0.5, -1], [1.5, -0.5], [0.3, 0.3],
    [0.8, 1.2]], "segments": 12, "samples": 8, "angle": 270}}]})");
  EXPECT_EQ(v.objects[0].mesh->triangle_count(), 2u * 12 * 8);
  EXPECT_NE(error_of(R"({"objects": [{"revolve": {"profile": [[-1, 0], [1, 1]]}}]})").find("r must be >= 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"revolve": {"curve": "bezier", "profile": [[1, 0], [1, 1]]}}]})")
                .find("3k + 1 control points at objects[0].revolve.profile"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"revolve": {"curve": "spline", "profile": [[1, 0], [1, 1]]}}]})")
                .find("did you mean 'bspline'"),
            std::string::npos);
  try {  // refused before anything is allocated
    parse_scene(R"({"objects": [{"sphere": {"slices": 65536, "stacks": 65536}}]})", dir, nullptr, std::size_t{1} << 30);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.describe().find("the shape needs more than the memory limit of 1024 MiB"), std::string::npos);
  }
}

TEST(Scene, NormalOptionsForMeshesWithoutNormals) {
  const auto tmp = testing::scratch_dir("glint-scene-normals");
  std::ofstream(tmp / "q.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  const Scene s = parse_scene(R"({"objects": [{"mesh": "q.obj"}, {"mesh": "q.obj", "normals": {"faceted": true}},
    {"mesh": "q.obj", "normals": {"weighting": "angle", "creaseAngle": 10}}, {"mesh": "q.obj"}]})",
                              tmp / "s.json");
  EXPECT_EQ(s.objects[0].mesh->positions.size(), 4u);
  EXPECT_EQ(s.objects[1].mesh->positions.size(), 6u);  // the two faces apart
  EXPECT_EQ(s.objects[2].mesh->positions.size(), 6u);  // they meet at more than 10 degrees
  EXPECT_EQ(s.objects[0].mesh, s.objects[3].mesh);
  EXPECT_NE(s.objects[0].mesh, s.objects[1].mesh);
  EXPECT_NE(error_of(R"({"objects": [{"mesh": "meshes/plane.obj", "normals": {"weighting": "angel"}}]})")
                .find("did you mean 'angle'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"mesh": "meshes/plane.obj", "normals": {"creaseAngle": 200}}]})")
                .find("at objects[0].normals.creaseAngle"),
            std::string::npos);
  std::filesystem::remove_all(tmp);
}

TEST(Scene, MeshesAreSharedAndMtlMaterialsUsed) {
  const auto tmp = testing::scratch_dir("glint-scene-test");
  std::ofstream(tmp / "m.mtl") << "newmtl red\nKa 0.1 0 0\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nKe 0.05 0 0\nNs 42\n";
  std::ofstream(tmp / "t.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
  const Scene s = parse_scene(R"({"objects": [{"mesh": "t.obj"}, {"mesh": "t.obj", "material": {}}]})", tmp / "s.json");
  EXPECT_EQ(s.objects[0].mesh, s.objects[1].mesh);
  EXPECT_EQ(s.objects[0].material.diffuse, Color(0.9f, 0.1f, 0.1f, 1.0f));
  EXPECT_EQ(s.objects[0].material.emission, Color(0.05f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(s.objects[0].material.shininess, 42.0f);
  EXPECT_EQ(s.objects[1].material.diffuse, Color(0.8f, 0.8f, 0.8f, 1.0f));  // named material wins
  std::filesystem::remove_all(tmp);
}

TEST(Scene, ACacheKeepsShapesByTheirParameters) {
  const std::string text = R"({"objects": [{"sphere": {"slices": 9}}, {"sphere": {"slices": 9}}, {"sphere": {}}]})";
  MeshCache cache;
  const Scene a = parse_scene(text, "s.json", {}, nullptr, SIZE_MAX, &cache);
  const Scene b = parse_scene(text, "s.json", {}, nullptr, SIZE_MAX, &cache);
  EXPECT_EQ(a.objects[0].mesh, a.objects[1].mesh);
  EXPECT_EQ(a.objects[0].mesh, b.objects[0].mesh);  // made once
  EXPECT_NE(a.objects[0].mesh, a.objects[2].mesh);
  EXPECT_EQ(a.objects[2].mesh->positions, make_sphere(1.0f, 32, 16).positions);
  // Without one, a read shares them among its objects only.
  const Scene c = parse_scene(text, "s.json"), d = parse_scene(text, "s.json");
  EXPECT_EQ(c.objects[0].mesh, c.objects[1].mesh);
  EXPECT_NE(c.objects[0].mesh, d.objects[0].mesh);
  EXPECT_EQ(c.objects[0].mesh->positions, a.objects[0].mesh->positions);
}

TEST(Scene, DefaultSceneIsLitTheLecturesWay) {
  const Scene s = default_scene();
  EXPECT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.lights.size(), 3u);
  EXPECT_GT(s.objects[0].mesh->triangle_count(), 1000u);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

Scene with_overrides(const std::string& text, std::vector<SceneOverride> overrides) {
  return parse_scene(text, dir, overrides);
}

// An override of one field of a preset or of a named material applies to that
// object alone: its material is the preset (or the named one) with that field
// replaced; the document keeps the name as the material's base.
TEST(Scene, OverridesOfOneFieldOfANamedMaterial) {
  const std::string text = R"({"materials": {"red": {"diffuse": [1, 0, 0], "shininess": 30}},
    "objects": [{"sphere": {}, "material": "preset:gold"}, {"sphere": {}, "material": "red"},
                {"sphere": {}, "material": "red"}]})";
  const Material gold = *find_material_preset("gold");
  const Scene s = with_overrides(text, {{"objects[0].material.shininess", "10"}, {"objects[1].material.shininess", "5"}});
  Material expected = gold;
  expected.shininess = 10;
  EXPECT_EQ(s.objects[0].material.diffuse, gold.diffuse);
  EXPECT_EQ(s.objects[0].material.specular, gold.specular);
  EXPECT_EQ(s.objects[0].material.ambient, gold.ambient);
  EXPECT_EQ(s.objects[0].material.shininess, 10.0f);
  EXPECT_EQ(s.objects[1].material.diffuse, Color(1, 0, 0, 1));
  EXPECT_EQ(s.objects[1].material.shininess, 5.0f);
  EXPECT_EQ(s.objects[2].material.shininess, 30.0f);  // the other object naming "red" keeps it
  // The same as writing the base out.
  const Scene spelled = parse(R"({"objects": [{"sphere": {}, "material": {"base": "preset:gold", "shininess": 10}}]})");
  EXPECT_EQ(spelled.objects[0].material.diffuse, s.objects[0].material.diffuse);
  EXPECT_EQ(spelled.objects[0].material.shininess, 10.0f);
  // A back material too, and a color field.
  const Scene back = with_overrides(R"({"objects": [{"sphere": {}, "backMaterial": "preset:jade"}]})",
                                    {{"objects[0].backMaterial.diffuse", "[0,0,1]"}});
  EXPECT_EQ(back.objects[0].back_material.diffuse, Color(0, 0, 1, 1));
  EXPECT_EQ(back.objects[0].back_material.specular, find_material_preset("jade")->specular);
  // Bad bases name their place.
  EXPECT_NE(error_of(R"({"objects": [{"sphere": {}, "material": {"base": "preset:glod"}}]})")
                .find("no material preset named 'glod' (did you mean 'preset:gold'?); `glint materials` lists them at objects[0].material.base"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"materials": {"a": {"base": "b"}, "b": {}}, "objects": [{"sphere": {}}]})")
                .find("a named material's base must be a preset"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"objects": [{"sphere": {}, "material": {"base": 3}}]})").find("objects[0].material.base"),
            std::string::npos);
}

// A light's intensity multiplies its ambient, diffuse and specular colors
// (the lecture's single I_L) when the scene is lit, and nothing else.
TEST(Scene, LightIntensityScalesItsColors) {
  const Scene s = parse(R"({"lights": [{"diffuse": [0.5, 0.25, 1], "specular": [0.1, 0.2, 0.3],
    "ambient": [0.05, 0.05, 0.05], "intensity": 2}, {"intensity": 0}], "objects": [{"sphere": {}}]})");
  EXPECT_EQ(s.lights[0].intensity, 2.0f);
  EXPECT_EQ(s.lights[0].light.diffuse, Color(0.5f, 0.25f, 1.0f, 1.0f));  // as written
  const std::vector<Light> lit = eye_space_lights(s);
  ASSERT_EQ(lit.size(), 2u);
  EXPECT_EQ(lit[0].diffuse, Color(1.0f, 0.5f, 2.0f, 1.0f));
  EXPECT_EQ(lit[0].specular, Color(0.2f, 0.4f, 0.6f, 1.0f));
  EXPECT_EQ(lit[0].ambient, Color(0.1f, 0.1f, 0.1f, 1.0f));
  EXPECT_EQ(lit[1].diffuse, Color(0.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_NE(error_of(R"({"lights": [{"intensity": -1}], "objects": [{"sphere": {}}]})")
                .find("must be >= 0, found -1 at lights[0].intensity"),
            std::string::npos);
  // In pixels: intensity 2 is the colors written doubled.
  const Scene doubled = parse(R"({"width": 64, "height": 48, "lights": [{"diffuse": [1, 0.5, 2],
    "specular": [0.2, 0.4, 0.6], "ambient": [0.1, 0.1, 0.1]}],
    "objects": [{"sphere": {}, "material": {"specular": [0.5, 0.5, 0.5], "shininess": 20}}]})");
  const Scene scaled = parse(R"({"width": 64, "height": 48, "lights": [{"diffuse": [0.5, 0.25, 1],
    "specular": [0.1, 0.2, 0.3], "ambient": [0.05, 0.05, 0.05], "intensity": 2}],
    "objects": [{"sphere": {}, "material": {"specular": [0.5, 0.5, 0.5], "shininess": 20}}]})");
  EXPECT_EQ(render(doubled, {}).rgb, render(scaled, {}).rgb);
}

}  // namespace
}  // namespace glint
