// Scene files (contract version 1): the Scene assembled from its parts, each
// read through scene_io's Reader.
#include "glint/scene.hpp"

#include "glint/presets.hpp"

#include "scene/scene_io.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

namespace glint {

std::string_view to_string(Shading shading) noexcept {
  switch (shading) {
    case Shading::flat:
      return "flat";
    case Shading::gouraud:
      return "gouraud";
    case Shading::phong:
      return "phong";
    case Shading::normals:
      return "normals";
  }
  return "phong";
}

std::optional<Shading> shading_from_string(std::string_view name) noexcept {
  for (auto s : {Shading::flat, Shading::gouraud, Shading::phong, Shading::normals})
    if (to_string(s) == name) return s;
  return std::nullopt;
}

namespace {

using namespace scene_io;

Camera read_camera(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path, {"eye", "target", "up", "fovy", "orthographic", "near", "far"});
  Camera c;
  if (j.contains("eye")) c.eye = r.vec3(j["eye"], path + ".eye");
  if (j.contains("target")) c.target = r.vec3(j["target"], path + ".target");
  if (j.contains("up")) c.up = r.vec3(j["up"], path + ".up");
  if (j.contains("fovy")) {
    c.fovy = r.number(j["fovy"], path + ".fovy");
    if (!(c.fovy > 0.0f && c.fovy < 180.0f))
      r.fail(path + ".fovy", "must be in (0, 180) degrees, found " + Reader::format(c.fovy));
  }
  if (j.contains("orthographic")) {
    const std::string p = path + ".orthographic";
    r.expect_object(j["orthographic"], p, {"height"});
    if (!j["orthographic"].contains("height")) r.fail(p, "missing key 'height'");
    const float h = r.number(j["orthographic"]["height"], p + ".height");
    if (!(h > 0.0f)) r.fail(p + ".height", "must be > 0, found " + Reader::format(h));
    c.orthographic_height = h;
  }
  if (j.contains("near")) c.near_plane = r.number(j["near"], path + ".near");
  if (j.contains("far")) c.far_plane = r.number(j["far"], path + ".far");
  if (!c.orthographic_height && !(c.near_plane > 0.0f))
    r.fail(path + ".near", "must be > 0 for a perspective camera, found " + Reader::format(c.near_plane));
  if (!(c.far_plane > c.near_plane))
    r.fail(path + ".far",
           "must be greater than near (" + Reader::format(c.near_plane) + "), found " + Reader::format(c.far_plane));
  const Vec3 view = c.target - c.eye;
  if (glm::length(view) == 0.0f) r.fail(path + ".target", "must differ from eye");
  const Vec3 side = glm::cross(view, c.up);
  if (!(glm::length(side) > 1e-6f * glm::length(view) * glm::length(c.up)))
    r.fail(path + ".up", "must not be parallel to the view direction (or zero)");
  return c;
}

// A color where a spectrum may stand: "spectrum:NAME" or [[nm, value], ...].
// `rgb` gets the color (for a spectrum, a reflectance's under D65, a light's
// own); the spectrum is returned, or nothing for an RGB color.
enum class ColorKind { reflectance, light };
std::optional<Spectrum> read_color(const Reader& r, const Json& j, const std::string& path, Color& rgb,
                                   ColorKind kind) {
  const bool named = j.is_string();
  if (!named && !(j.is_array() && !j.empty() && j[0].is_array())) {
    rgb = r.color(j, path);
    return std::nullopt;
  }
  Spectrum s;
  if (named) {
    const std::string& text = j.get_ref<const std::string&>();
    if (text.rfind("spectrum:", 0) != 0)
      r.fail(path, "expected a color ([r, g, b]) or a spectrum (\"spectrum:NAME\" or [[nm, value], ...]), found \"" +
                       text + "\"");
    const std::string name = text.substr(9);
    const auto names = spectrum_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
      r.fail(path, "no spectrum named '" + name + "'" + suggestion(name, names, "spectrum:") + "; known: " + list);
    }
    try {
      s = named_spectrum(name);
    } catch (const InputError& e) {
      r.fail(path, "cannot read spectrum:" + name + ": " + e.describe());
    }
  } else {
    if (j.size() > 100000) r.fail(path, "more than 100000 [nm, value] pairs");
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string p = Reader::index(path, i);
      if (!j[i].is_array() || j[i].size() != 2)
        r.fail(p, std::string("expected a pair [nm, value], found ") +
                      (j[i].is_array() ? "an array of " + std::to_string(j[i].size()) : std::string(type_name(j[i]))));
      const float nm = r.number(j[i][0], Reader::index(p, 0)), v = r.number(j[i][1], Reader::index(p, 1));
      if (!(nm > 0.0f && nm <= 100000.0f))
        r.fail(Reader::index(p, 0), "a wavelength in nm must be in (0, 100000], found " + Reader::format(nm));
      if (!s.nm.empty() && !(nm > s.nm.back()))
        r.fail(Reader::index(p, 0),
               "wavelengths must increase: " + Reader::format(nm) + " after " + Reader::format(s.nm.back()));
      s.nm.push_back(nm), s.value.push_back(v);
    }
  }
  try {
    const Vec3 c = kind == ColorKind::light ? rgb_of_light(s) : rgb_of_reflectance(s);
    rgb = Color(c, 1.0f);
  } catch (const InputError& e) {
    r.fail(path, "a spectrum needs the CIE tables: " + e.describe());
  }
  return s;
}

LightModel read_light_model(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path, {"ambient", "localViewer", "twoSided", "separateSpecular"});
  LightModel m;
  if (j.contains("ambient"))
    if (auto s = read_color(r, j["ambient"], path + ".ambient", m.ambient, ColorKind::light))
      m.ambient_spectrum = std::make_shared<const Spectrum>(std::move(*s));
  if (j.contains("localViewer")) m.local_viewer = r.boolean(j["localViewer"], path + ".localViewer");
  if (j.contains("twoSided")) m.two_sided = r.boolean(j["twoSided"], path + ".twoSided");
  if (j.contains("separateSpecular"))
    m.separate_specular = r.boolean(j["separateSpecular"], path + ".separateSpecular");
  return m;
}

SceneLight read_light(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path,
                  {"position", "space", "ambient", "diffuse", "specular", "attenuation", "spotDirection", "spotCutoff",
                   "spotExponent", "intensity", "enabled"});
  SceneLight s;
  Light& l = s.light;
  if (j.contains("position")) {
    const auto p = r.numbers(j["position"], path + ".position", 3, 4);
    l.position = {p[0], p[1], p[2], p.size() == 4 ? p[3] : 1.0f};
  }
  if (j.contains("space"))
    s.space =
        r.choice<LightSpace>(j["space"], path + ".space", {{"world", LightSpace::world}, {"eye", LightSpace::eye}});
  LightSpectra spectra;
  if (j.contains("ambient"))
    spectra.ambient = read_color(r, j["ambient"], path + ".ambient", l.ambient, ColorKind::light);
  if (j.contains("diffuse"))
    spectra.diffuse = read_color(r, j["diffuse"], path + ".diffuse", l.diffuse, ColorKind::light);
  if (j.contains("specular"))
    spectra.specular = read_color(r, j["specular"], path + ".specular", l.specular, ColorKind::light);
  if (spectra.ambient || spectra.diffuse || spectra.specular)
    l.spectra = std::make_shared<const LightSpectra>(std::move(spectra));
  if (j.contains("attenuation")) {
    const std::string p = path + ".attenuation";
    const auto a = r.numbers(j["attenuation"], p, 3, 3);
    for (std::size_t i = 0; i < 3; ++i)
      if (a[i] < 0.0f) r.fail(Reader::index(p, i), "must be >= 0, found " + Reader::format(a[i]));
    if (a[0] == 0.0f && a[1] == 0.0f && a[2] == 0.0f) r.fail(p, "must not be all zero");
    l.constant_attenuation = a[0], l.linear_attenuation = a[1], l.quadratic_attenuation = a[2];
  }
  if (j.contains("spotDirection")) {
    l.spot_direction = r.vec3(j["spotDirection"], path + ".spotDirection");
    if (glm::length(l.spot_direction) == 0.0f) r.fail(path + ".spotDirection", "must not be zero");
  }
  if (j.contains("spotCutoff")) {
    l.spot_cutoff = r.number(j["spotCutoff"], path + ".spotCutoff");
    if (!((l.spot_cutoff >= 0.0f && l.spot_cutoff <= 90.0f) || l.spot_cutoff == 180.0f))
      r.fail(path + ".spotCutoff", "must be in [0, 90] or exactly 180, found " + Reader::format(l.spot_cutoff));
  }
  if (j.contains("spotExponent")) l.spot_exponent = r.number_at_least(j["spotExponent"], path + ".spotExponent", 0.0f);
  if (j.contains("intensity")) s.intensity = r.number_at_least(j["intensity"], path + ".intensity", 0.0f);
  if (j.contains("enabled")) l.enabled = r.boolean(j["enabled"], path + ".enabled");
  return s;
}

// A material reference given by name: "preset:NAME", or a name from
// `materials` (where `named` is given).
Material named_material(const Reader& r, const std::string& name, const std::string& path,
                        const std::map<std::string, Material>* named) {
  if (name.rfind("preset:", 0) == 0) {
    const std::string preset = name.substr(7);
    if (const auto m = find_material_preset(preset)) return *m;
    std::vector<std::string_view> names;
    for (const MaterialPreset& p : material_presets()) names.push_back(p.name);
    r.fail(path, "no material preset named '" + preset + "'" + suggestion(preset, names, "preset:") +
                     "; `glint materials` lists them");
  }
  if (!named) r.fail(path, "a named material's base must be a preset (\"preset:NAME\"), found '" + name + "'");
  const auto it = named->find(name);
  if (it != named->end()) return it->second;
  std::vector<std::string_view> names;
  for (const auto& entry : *named) names.push_back(entry.first);
  r.fail(path, "no material named '" + name + "' in materials" + suggestion(name, names));
}

// An inline material. With `base` ("preset:NAME", or a name from `named`),
// it starts as that material and its own keys replace the base's.
Material read_material(const Reader& r, const Json& j, const std::string& path,
                       const std::map<std::string, Material>* named) {
  r.expect_object(j, path, {"base", "emission", "ambient", "diffuse", "specular", "shininess", "texture"});
  Material m;
  if (j.contains("base")) m = named_material(r, r.string(j["base"], path + ".base"), path + ".base", named);
  // k_e is light given off; k_a, k_d and k_s are reflectances.
  MaterialSpectra spectra = m.spectra ? *m.spectra : MaterialSpectra{};
  const auto slot = [&](const char* key, Color& rgb, std::optional<Spectrum>& spectrum, ColorKind kind) {
    if (j.contains(key)) spectrum = read_color(r, j[key], path + "." + key, rgb, kind);
  };
  slot("emission", m.emission, spectra.emission, ColorKind::light);
  slot("ambient", m.ambient, spectra.ambient, ColorKind::reflectance);
  slot("diffuse", m.diffuse, spectra.diffuse, ColorKind::reflectance);
  slot("specular", m.specular, spectra.specular, ColorKind::reflectance);
  m.spectra = nullptr;
  if (spectra.emission || spectra.ambient || spectra.diffuse || spectra.specular)
    m.spectra = std::make_shared<const MaterialSpectra>(std::move(spectra));
  if (j.contains("shininess")) m.shininess = r.number_at_least(j["shininess"], path + ".shininess", 0.0f);
  if (j.contains("texture")) m.texture = r.texture(j["texture"], path + ".texture");
  return m;
}

// A material reference: a name from `materials`, a preset, or an inline material.
Material material_ref(const Reader& r, const Json& j, const std::string& path,
                      const std::map<std::string, Material>& named) {
  if (j.is_string()) return named_material(r, j.get_ref<const std::string&>(), path, &named);
  if (!j.is_object())
    r.fail(path, std::string("expected a material name or an inline material, found ") + type_name(j));
  return read_material(r, j, path, &named);
}

std::vector<TransformStep> read_transform(const Reader& r, const Json& j, const std::string& path) {
  if (!j.is_array()) r.fail(path, std::string("expected an array of steps, found ") + type_name(j));
  std::vector<TransformStep> steps;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = Reader::index(path, i);
    const Json& step = j[i];
    r.expect_object(step, p, {"translate", "rotate", "scale", "matrix"});
    if (step.size() != 1)
      r.fail(p, "each step has exactly one of translate, rotate, scale, matrix; found " + std::to_string(step.size()) +
                    " keys");
    TransformStep t;
    const std::string& key = step.begin().key();
    const std::string kp = p + "." + key;
    std::vector<float> v;
    if (key == "translate")
      t.kind = TransformStep::Kind::translate, v = r.numbers(step[key], kp, 3, 3);
    else if (key == "scale")
      t.kind = TransformStep::Kind::scale, v = r.numbers(step[key], kp, 3, 3);
    else if (key == "rotate") {
      t.kind = TransformStep::Kind::rotate;
      v = r.numbers(step[key], kp, 4, 4);
      if (v[1] == 0.0f && v[2] == 0.0f && v[3] == 0.0f) r.fail(kp, "the rotation axis must not be zero");
    } else {
      t.kind = TransformStep::Kind::matrix;
      v = r.numbers(step[key], kp, 16, 16);
    }
    std::copy(v.begin(), v.end(), t.values.begin());
    steps.push_back(t);
  }
  return steps;
}

// How normals are made for an OBJ without `vn`.
NormalOptions read_normal_options(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path, {"weighting", "creaseAngle", "faceted"});
  NormalOptions n;
  if (j.contains("weighting"))
    n.weighting = r.choice<NormalOptions::Weighting>(
        j["weighting"], path + ".weighting",
        {{"area", NormalOptions::Weighting::area}, {"angle", NormalOptions::Weighting::angle}});
  if (j.contains("creaseAngle")) {
    n.crease_angle = r.number(j["creaseAngle"], path + ".creaseAngle");
    if (!(n.crease_angle >= 0.0f && n.crease_angle <= 180.0f))
      r.fail(path + ".creaseAngle", "must be in [0, 180] degrees, found " + Reader::format(n.crease_angle));
  }
  if (j.contains("faceted")) n.faceted = r.boolean(j["faceted"], path + ".faceted");
  return n;
}

Scene read_scene(const Json& root, const std::filesystem::path& file, Warnings* warnings, std::size_t max_mesh_bytes,
                 MeshCache* cache) {
  const std::string name = file.string();
  // Textures take at most the meshes' memory limit, 4 bytes a texel with the mipmaps.
  const Reader r(name, file.parent_path(), max_mesh_bytes / 4);
  r.expect_object(root, "",
                  {"width", "height", "samples", "background", "camera", "model", "shading", "color", "lightModel",
                   "lights", "materials", "objects"});
  Scene scene;
  if (root.contains("width")) scene.width = r.integer(root["width"], "width", 1, 1 << 20);
  if (root.contains("height")) scene.height = r.integer(root["height"], "height", 1, 1 << 20);
  if (root.contains("samples")) {
    scene.samples = r.integer(root["samples"], "samples", 0, 1 << 20);
    if (scene.samples != 1 && scene.samples != 4)
      r.fail("samples", "must be 1 or 4 (4: OpenGL multisampling), found " + std::to_string(scene.samples));
  }
  if (root.contains("background")) scene.background = r.color(root["background"], "background");
  if (root.contains("camera")) scene.camera = read_camera(r, root["camera"], "camera");
  if (root.contains("model")) {
    const std::string& m = r.string(root["model"], "model");
    const auto model = illumination_model_from_string(m);
    if (!model)
      r.fail("model", "unknown model \"" + m + "\"; expected emissive, ambient, lambert, blinn-phong or phong" +
                          suggestion(m, {"emissive", "ambient", "lambert", "blinn-phong", "phong"}));
    scene.model = *model;
  }
  if (root.contains("shading")) {
    const std::string& s = r.string(root["shading"], "shading");
    const auto shading = shading_from_string(s);
    if (!shading)
      r.fail("shading", "unknown shading \"" + s + "\"; expected flat, gouraud, phong or normals" +
                            suggestion(s, {"flat", "gouraud", "phong", "normals"}));
    scene.shading = *shading;
  }
  if (root.contains("color")) {
    scene.color =
        r.choice<ColorMode>(root["color"], "color", {{"rgb", ColorMode::rgb}, {"spectral", ColorMode::spectral}});
    if (scene.color == ColorMode::spectral) try {
        (void)spectrum_xyz(Spectrum{{560.0f}, {1.0f}});
      } catch (const InputError& e) {
        r.fail("color", "spectral color needs the CIE tables: " + e.describe());
      }
  }
  if (root.contains("lightModel")) scene.light_model = read_light_model(r, root["lightModel"], "lightModel");
  if (root.contains("lights")) {
    const Json& lights = root["lights"];
    if (!lights.is_array()) r.fail("lights", std::string("expected an array, found ") + type_name(lights));
    for (std::size_t i = 0; i < lights.size(); ++i)
      scene.lights.push_back(read_light(r, lights[i], Reader::index("lights", i)));
  }
  std::map<std::string, Material> named;
  if (root.contains("materials")) {
    const Json& mats = root["materials"];
    if (!mats.is_object()) r.fail("materials", std::string("expected an object, found ") + type_name(mats));
    for (auto it = mats.begin(); it != mats.end(); ++it)
      named[it.key()] = read_material(r, it.value(), "materials." + it.key(), nullptr);
  }
  if (!root.contains("objects")) r.fail("objects", "missing key 'objects' (the list of what is drawn)");
  const Json& objects = root["objects"];
  if (!objects.is_array()) r.fail("objects", std::string("expected an array, found ") + type_name(objects));

  // Meshes by file and normal options: objects that name the same ones share them.
  MeshCache local;
  auto& meshes = cache ? cache->meshes : local.meshes;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string p = Reader::index("objects", i);
    const Json& o = objects[i];
    r.expect_object(o, p,
                    {"mesh", "sphere", "cube", "plane", "cylinder", "cone", "torus", "teapot", "revolve", "normals",
                     "material", "backMaterial", "transform"});
    std::vector<std::string> shapes;
    for (const char* key : {"mesh", "sphere", "cube", "plane", "cylinder", "cone", "torus", "teapot", "revolve"})
      if (o.contains(key)) shapes.emplace_back(key);
    if (shapes.empty())
      r.fail(p,
             "missing key 'mesh' (path of an OBJ file) or a generated shape (sphere, cube, plane, cylinder, cone, "
             "torus, teapot, revolve)");
    if (shapes.size() > 1) r.fail(p, "has both '" + shapes[0] + "' and '" + shapes[1] + "'; an object has one shape");
    Object obj;
    if (o.contains("material")) obj.material = material_ref(r, o["material"], p + ".material", named);
    if (o.contains("transform")) obj.transform = read_transform(r, o["transform"], p + ".transform");
    if (shapes[0] != "mesh") {
      // Cached by kind and parameters: a shape is a function of them.
      auto& shape = meshes[{"shape:" + shapes[0], o[shapes[0]].dump()}];
      if (!shape)
        shape =
            std::make_shared<const Mesh>(read_shape(r, shapes[0], o[shapes[0]], p + "." + shapes[0], max_mesh_bytes));
      obj.mesh = shape;
      obj.back_material =
          o.contains("backMaterial") ? material_ref(r, o["backMaterial"], p + ".backMaterial", named) : obj.material;
      scene.objects.push_back(std::move(obj));
      continue;
    }
    const std::string& mesh_name = r.string(o["mesh"], p + ".mesh");
    if (mesh_name.empty()) r.fail(p + ".mesh", "must name an OBJ file");
    const std::filesystem::path mesh_path = r.resolve(mesh_name);
    NormalOptions normal_options;
    if (o.contains("normals")) normal_options = read_normal_options(r, o["normals"], p + ".normals");
    const std::string options_key = std::to_string(int(normal_options.weighting)) + "/" +
                                    std::to_string(normal_options.crease_angle) + "/" +
                                    std::to_string(normal_options.faceted);
    auto& mesh = meshes[{mesh_path, options_key}];
    if (!mesh) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(mesh_path, ec))
        r.fail(p + ".mesh", "cannot open mesh file '" + mesh_path.string() + "'");
      mesh = cache && cache->load
                 ? cache->load(mesh_path, warnings, max_mesh_bytes, normal_options)
                 : std::make_shared<const Mesh>(load_obj(mesh_path, warnings, max_mesh_bytes, normal_options));
    }
    obj.mesh = mesh;
    if (!mesh->colors.empty() && !o.contains("material")) {
      obj.color_material = {true, true};
      if (!o.contains("backMaterial")) obj.back_color_material = {true, true};
    }
    if (!o.contains("material") && mesh->material) obj.material = *mesh->material;
    obj.back_material =
        o.contains("backMaterial") ? material_ref(r, o["backMaterial"], p + ".backMaterial", named) : obj.material;
    if (!o.contains("material"))  // each usemtl run its MTL material (GL's default where none is found)
      for (const MeshRun& run : mesh->runs) {
        obj.run_materials.push_back(run.material.value_or(Material{}));
        obj.run_back_materials.push_back(o.contains("backMaterial") ? obj.back_material : obj.run_materials.back());
      }
    scene.objects.push_back(std::move(obj));
  }
  return scene;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::filesystem::path& file, Warnings* warnings,
                  std::size_t max_mesh_bytes) {
  return read_scene(parse_json(text, file.string()), file, warnings, max_mesh_bytes, nullptr);
}

Scene parse_scene(const std::string& text, const std::filesystem::path& file, std::span<const SceneOverride> overrides,
                  Warnings* warnings, std::size_t max_mesh_bytes, MeshCache* cache) {
  Json root = parse_json(text, file.string());
  for (const SceneOverride& o : overrides) apply_override(root, o, file.string());
  return read_scene(root, file, warnings, max_mesh_bytes, cache);
}

std::string read_scene_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(path, ec)) throw InputError(path.string(), "cannot open scene file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scene load_scene(const std::filesystem::path& path, Warnings* warnings, std::size_t max_mesh_bytes) {
  return parse_scene(read_scene_text(path), path, warnings, max_mesh_bytes);
}

Scene load_scene(const std::filesystem::path& path, std::span<const SceneOverride> overrides, Warnings* warnings,
                 std::size_t max_mesh_bytes, MeshCache* cache) {
  return parse_scene(read_scene_text(path), path, overrides, warnings, max_mesh_bytes, cache);
}

}  // namespace glint
