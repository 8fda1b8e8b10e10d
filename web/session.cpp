// The shading explorer's engine (see session.hpp).
#include "session.hpp"

#include "glint/presets.hpp"
#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/shading.hpp"
#include "glint/terms.hpp"
#include "glint/version.hpp"

#include "render/probe.hpp"
#include "scene/scene_io.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace glint::web {
namespace {

using glint::scene_io::Json;

Json numbers(const float* v, int n) {
  Json a = Json::array();
  for (int i = 0; i < n; ++i) a.push_back(json_number(v[i]));
  return a;
}
Json color(const glint::Color& c) { return c.a == 1.0f ? numbers(&c.r, 3) : numbers(&c.r, 4); }
Json vec3(const glint::Vec3& v) { return numbers(&v.x, 3); }

Json material_json(const glint::Material& m) {
  return {{"emission", color(m.emission)},
          {"ambient", color(m.ambient)},
          {"diffuse", color(m.diffuse)},
          {"specular", color(m.specular)},
          {"shininess", json_number(m.shininess)}};
}

Json light_json(const glint::SceneLight& l) {
  const glint::Light& g = l.light;
  return {{"position", numbers(&g.position.x, 4)},
          {"space", l.space == glint::LightSpace::eye ? "eye" : "world"},
          {"ambient", color(g.ambient)},
          {"diffuse", color(g.diffuse)},
          {"specular", color(g.specular)},
          {"attenuation", Json::array({json_number(g.constant_attenuation), json_number(g.linear_attenuation),
                                       json_number(g.quadratic_attenuation)})},
          {"spotDirection", vec3(g.spot_direction)},
          {"spotCutoff", json_number(g.spot_cutoff)},
          {"spotExponent", json_number(g.spot_exponent)},
          {"intensity", json_number(l.intensity)},
          {"enabled", g.enabled}};
}

// Every value of a scene, defaults included, in the scene file's keys: what
// the page's controls show. Objects carry their materials, not their meshes.
Json scene_values(const glint::Scene& s) {
  Json camera = {{"eye", vec3(s.camera.eye)},
                 {"target", vec3(s.camera.target)},
                 {"up", vec3(s.camera.up)},
                 {"fovy", json_number(s.camera.fovy)},
                 {"near", json_number(s.camera.near_plane)},
                 {"far", json_number(s.camera.far_plane)}};
  if (s.camera.orthographic_height) camera["orthographic"] = {{"height", json_number(*s.camera.orthographic_height)}};
  Json lights = Json::array();
  for (const glint::SceneLight& l : s.lights) lights.push_back(light_json(l));
  Json objects = Json::array();
  for (const glint::Object& o : s.objects)
    objects.push_back({{"material", material_json(o.material)}, {"backMaterial", material_json(o.back_material)}});
  const glint::LightModel& lm = s.light_model;
  return {{"width", s.width},
          {"height", s.height},
          {"samples", s.samples},
          {"background", color(s.background)},
          {"camera", camera},
          {"model", std::string(glint::to_string(s.model))},
          {"shading", std::string(glint::to_string(s.shading))},
          {"color", std::string(glint::to_string(s.color))},
          {"lightModel",
           {{"ambient", color(lm.ambient)},
            {"localViewer", lm.local_viewer},
            {"twoSided", lm.two_sided},
            {"separateSpecular", lm.separate_specular}}},
          {"lights", lights},
          {"objects", objects}};
}

// The scene file of glint::scene_for_model: what `glint render model.obj`
// draws, written out so that it can be edited and saved.
Json model_scene_json(const glint::Scene& s, const std::string& model_file) {
  Json doc = scene_values(s);
  Json object = {{"mesh", model_file}, {"normals", {{"creaseAngle", glint::model_crease_angle}}}};
  // One material for the model; where usemtl gives its runs theirs, the MTL's.
  if (s.objects.at(0).run_materials.empty()) object["material"] = material_json(s.objects.at(0).material);
  doc["objects"] = Json::array({object});
  return doc;
}

double now_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

std::string describe(const std::exception& e) {
  if (const auto* input = dynamic_cast<const glint::InputError*>(&e)) return input->describe();
  return e.what();
}

}  // namespace

Image& Session::image(int slot) {
  if (slot < 0 || static_cast<std::size_t>(slot) >= images_.size())
    throw InputError("",
                     "no image slot " + std::to_string(slot) + " (there are " + std::to_string(images_.size()) + ")");
  return images_[static_cast<std::size_t>(slot)];
}
const Image& Session::image(int slot) const { return const_cast<Session*>(this)->image(slot); }

std::string Session::timings() const {
  return Json{{"geometry", timings_.geometry},
              {"binning", timings_.binning},
              {"raster", timings_.raster},
              {"shading", timings_.shading}}
      .dump();
}

std::string Session::scene() const { return doc_.dump(1); }

std::string Session::probe(int x, int y) const { return glint::probe(scene_, probe_image_, x, y).dump(); }

std::string Session::values() const { return scene_values(scene_).dump(); }

std::string Session::load(const std::string& text, const std::string& file) {
  try {
    glint::MeshCache cache;
    Json doc = glint::scene_io::parse_json(text, file);
    glint::Scene scene = read(doc, file, cache);
    commit(std::move(doc), file, std::move(scene), std::move(cache));
    return {};
  } catch (const std::exception& e) {
    return describe(e);
  }
}

std::string Session::load_model(const std::string& file) {
  try {
    glint::Warnings warnings;
    glint::NormalOptions normals;
    normals.crease_angle = glint::model_crease_angle;
    auto mesh = std::make_shared<const glint::Mesh>(glint::load_obj(file, &warnings, SIZE_MAX, normals));
    const glint::Scene framed = glint::scene_for_model(mesh);
    const std::filesystem::path path(file);
    Json doc = model_scene_json(framed, path.filename().string());
    const std::string scene_file = (path.parent_path() / "scene.json").string();
    glint::MeshCache cache;
    glint::Scene scene = read(doc, scene_file, cache);
    commit(std::move(doc), scene_file, std::move(scene), std::move(cache));
    return {};
  } catch (const std::exception& e) {
    return describe(e);
  }
}

std::string Session::set(const std::string& path, const std::string& value) {
  try {
    Json doc = doc_;
    glint::scene_io::apply_override(doc, {path, value}, file_);
    glint::Scene scene = read(doc, file_, cache_);
    doc_ = std::move(doc);
    scene_ = std::move(scene);
    return {};
  } catch (const std::exception& e) {
    return describe(e);
  }
}

std::string Session::render(const std::string& view, int slot) {
  try {
    glint::Image& image = this->image(slot);
    const double start = now_ms();
    glint::RenderOptions options;
    options.threads = 1;
    options.max_memory = std::size_t{1} << 30;
    const glint::Scene* scene = &scene_;
    glint::Scene other;
    if (const auto eq = view.find('='); eq != std::string::npos) {
      Json doc = doc_;
      glint::scene_io::apply_override(doc, {view.substr(0, eq), view.substr(eq + 1)}, file_);
      other = read(doc, file_, cache_);
      scene = &other;
    } else if (view != "render") {
      const glint::Term* term = nullptr;
      for (const glint::Term& t : glint::all_terms)
        if (glint::to_string(t) == view) term = &t;
      if (!term) throw glint::InputError("", "unknown view '" + view + "'");
      other = glint::scene_of_term(scene_, *term);
      scene = &other;
    }
    renderer_.render(*scene, options, image, &timings_);
    if (scene == &scene_) probe_image_ = image;
    ms_ = now_ms() - start;
    return {};
  } catch (const std::exception& e) {
    return describe(e);
  }
}

std::string Session::difference(int a, int b, int out, int amplify) {
  try {
    glint::Difference d = glint::difference(image(a), image(b), amplify);
    image(out) = std::move(d.image);
    return Json{{"max", d.max}, {"pixels", d.pixels}, {"amplify", d.amplify}}.dump();
  } catch (const std::exception& e) {
    return Json{{"error", describe(e)}}.dump();
  }
}

const std::vector<std::uint8_t>& Session::rgba(int slot) {
  const glint::Image& image = this->image(slot);
  rgba_.resize(image.rgb.size() / 3 * 4);
  // A word a pixel: its three bytes and an opaque alpha (the last pixel's
  // read stays inside the image).
  const std::size_t n = image.rgb.size() / 3;
  const std::uint8_t* in = image.rgb.data();
  std::uint8_t* out = rgba_.data();
  for (std::size_t i = 0; i + 1 < n; ++i, in += 3, out += 4) {
    std::uint32_t word;
    std::memcpy(&word, in, 4);
    word = (word & 0x00ffffffu) | 0xff000000u;  // little-endian, as WebAssembly is
    std::memcpy(out, &word, 4);
  }
  if (n > 0) out[0] = in[0], out[1] = in[1], out[2] = in[2], out[3] = 255;
  return rgba_;
}

std::string Session::lobe(int object, float theta_in, bool cosine, int steps) const {
  if (object < 0 || static_cast<std::size_t>(object) >= scene_.objects.size() || steps < 1) return "null";
  const glint::Material& m = scene_.objects[static_cast<std::size_t>(object)].material;
  const glint::IlluminationModel model = scene_.model;
  const float a = glm::radians(theta_in);
  const glint::Vec3 n(0.0f, 1.0f, 0.0f), w_in(-std::sin(a), std::cos(a), 0.0f);
  Json r = Json::array(), g = Json::array(), b = Json::array();
  for (int s = 0; s <= steps; ++s) {
    const float t = glm::radians(-90.0f + 180.0f * static_cast<float>(s) / static_cast<float>(steps));
    const glint::Vec3 w_out(std::sin(t), std::cos(t), 0.0f);
    glint::Vec3 f = glint::brdf(model, m, n, w_in, w_out);
    if (cosine) f *= std::max(glm::dot(n, w_in), 0.0f);
    // Plain doubles: a plot's samples need no shortest form (and formatting
    // one costs more than the lobe).
    r.push_back(double(f.r)), g.push_back(double(f.g)), b.push_back(double(f.b));
  }
  return Json{{"r", r}, {"g", g}, {"b", b}, {"thetaIn", json_number(theta_in)}}.dump();
}

glint::Scene Session::read(const Json& doc, const std::string& file, glint::MeshCache& cache) const {
  // The library's reader, from the document's text: exactly what
  // `glint render` reads from the saved file.
  return glint::parse_scene(doc.dump(), file, {}, nullptr, std::size_t{1} << 30, &cache);
}

void Session::commit(Json doc, std::string file, glint::Scene scene, glint::MeshCache cache) {
  doc_ = std::move(doc), file_ = std::move(file), scene_ = std::move(scene), cache_ = std::move(cache);
}

std::string version() { return glint::version(); }

// The material presets, name and material, as JSON text.
std::string presets() {
  Json out = Json::array();
  for (const glint::MaterialPreset& p : glint::material_presets())
    out.push_back({{"name", std::string(p.name)},
                   {"description", std::string(p.description)},
                   {"material", material_json(p.material)}});
  return out.dump();
}

}  // namespace glint::web
