// The shading explorer's engine: glint::core behind a small JavaScript API
// (embind). The page's worker and the Node tests drive the same class.
//
// The scene's JSON document is the state: every change is an override at a
// JSON path (as `glint render -D`), validated by the library before it is
// kept, so the document always reads back as the scene on screen and a saved
// copy renders the same pixels with `glint render`.
#include "glint/render.hpp"
#include "glint/scene.hpp"
#include "glint/terms.hpp"
#include "glint/version.hpp"

#include "scene/scene_io.hpp"

#include "probe.hpp"
#include "glint/presets.hpp"
#include "glint/shading.hpp"

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using glint::scene_io::Json;
using emscripten::val;

// A float as the shortest decimal that reads back as the same float.
Json number(float v) {
  char buf[32];
  for (int digits = 1;; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(v));
    if (std::strtof(buf, nullptr) == v || digits == 9) return Json::parse(buf);
  }
}
Json numbers(const float* v, int n) {
  Json a = Json::array();
  for (int i = 0; i < n; ++i) a.push_back(number(v[i]));
  return a;
}
Json color(const glint::Color& c) { return c.a == 1.0f ? numbers(&c.r, 3) : numbers(&c.r, 4); }
Json vec3(const glint::Vec3& v) { return numbers(&v.x, 3); }

Json material_json(const glint::Material& m) {
  return {{"emission", color(m.emission)},
          {"ambient", color(m.ambient)},
          {"diffuse", color(m.diffuse)},
          {"specular", color(m.specular)},
          {"shininess", number(m.shininess)}};
}

Json light_json(const glint::SceneLight& l) {
  const glint::Light& g = l.light;
  return {{"position", numbers(&g.position.x, 4)},
          {"space", l.space == glint::LightSpace::eye ? "eye" : "world"},
          {"ambient", color(g.ambient)},
          {"diffuse", color(g.diffuse)},
          {"specular", color(g.specular)},
          {"attenuation", Json::array({number(g.constant_attenuation), number(g.linear_attenuation),
                                       number(g.quadratic_attenuation)})},
          {"spotDirection", vec3(g.spot_direction)},
          {"spotCutoff", number(g.spot_cutoff)},
          {"spotExponent", number(g.spot_exponent)},
          {"enabled", g.enabled}};
}

// Every value of a scene, defaults included, in the scene file's keys: what
// the page's controls show. Objects carry their materials, not their meshes.
Json scene_values(const glint::Scene& s) {
  Json camera = {{"eye", vec3(s.camera.eye)},   {"target", vec3(s.camera.target)},
                 {"up", vec3(s.camera.up)},     {"fovy", number(s.camera.fovy)},
                 {"near", number(s.camera.near_plane)}, {"far", number(s.camera.far_plane)}};
  if (s.camera.orthographic_height) camera["orthographic"] = {{"height", number(*s.camera.orthographic_height)}};
  Json lights = Json::array();
  for (const glint::SceneLight& l : s.lights) lights.push_back(light_json(l));
  Json objects = Json::array();
  for (const glint::Object& o : s.objects)
    objects.push_back({{"material", material_json(o.material)}, {"backMaterial", material_json(o.back_material)}});
  const glint::LightModel& lm = s.light_model;
  return {{"width", s.width},
          {"height", s.height},
          {"background", color(s.background)},
          {"camera", camera},
          {"model", std::string(glint::to_string(s.model))},
          {"shading", std::string(glint::to_string(s.shading))},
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
  doc["objects"] = Json::array({{{"mesh", model_file}, {"material", material_json(s.objects.at(0).material)}}});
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

class Explorer {
 public:
  // Reads a scene file's text; `file` names it in errors and is the base of
  // its relative paths. Returns "" or the one-line error; on an error the
  // scene stays as it was.
  std::string load(const std::string& text, const std::string& file) {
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

  // A model alone (an OBJ, with its MTL beside it), framed as `glint render
  // model.obj` frames it.
  std::string load_model(const std::string& file) {
    try {
      glint::Warnings warnings;
      auto mesh = std::make_shared<const glint::Mesh>(glint::load_obj(file, &warnings));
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

  // Sets the value (JSON text, or a bare string) at a JSON path, as `-D`
  // does. Returns "" or the one-line error; on an error nothing changes.
  std::string set(const std::string& path, const std::string& value) {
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

  // The current scene file, and what the view's JSON is relative to.
  std::string scene() const { return doc_.dump(1); }
  std::string file() const { return file_; }

  // Renders `view` into image slot `slot` (0 to 7): "render" (the scene),
  // a term's name (emission, ambient-global, ambient-lights, diffuse,
  // specular: each as `glint terms` draws it alone), or "KEY=VALUE" (the
  // scene with one more override, for comparing two settings). Returns ""
  // or the one-line error; ms() is the render's time.
  std::string render(const std::string& view, int slot) {
    try {
      glint::Image& image = images_.at(static_cast<std::size_t>(slot));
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
      renderer_.render(*scene, options, image);
      if (scene == &scene_) probe_image_ = image;
      ms_ = now_ms() - start;
      return {};
    } catch (const std::exception& e) {
      return describe(e);
    }
  }

  // glint compare's amplified difference of slots a and b, into slot `out`
  // (amplify 0: the largest power of two up to 64 that keeps it in range).
  // Returns {"max", "pixels", "amplify"} as JSON text, or the error.
  std::string difference(int a, int b, int out, int amplify) {
    try {
      glint::Difference d = glint::difference(images_.at(static_cast<std::size_t>(a)),
                                              images_.at(static_cast<std::size_t>(b)), amplify);
      images_.at(static_cast<std::size_t>(out)) = std::move(d.image);
      return Json{{"max", d.max}, {"pixels", d.pixels}, {"amplify", d.amplify}}.dump();
    } catch (const std::exception& e) {
      return Json{{"error", describe(e)}}.dump();
    }
  }

  // Slot i as RGBA bytes (a view into the module's memory, valid until the
  // next call), or as RGB; its size.
  val pixels(int slot) {
    const glint::Image& image = images_.at(static_cast<std::size_t>(slot));
    rgba_.resize(image.rgb.size() / 3 * 4);
    for (std::size_t i = 0, j = 0; i < image.rgb.size(); i += 3, j += 4) {
      rgba_[j] = image.rgb[i], rgba_[j + 1] = image.rgb[i + 1], rgba_[j + 2] = image.rgb[i + 2];
      rgba_[j + 3] = 255;
    }
    return val(emscripten::typed_memory_view(rgba_.size(), rgba_.data()));
  }
  val rgb(int slot) const {
    const glint::Image& image = images_.at(static_cast<std::size_t>(slot));
    return val(emscripten::typed_memory_view(image.rgb.size(), image.rgb.data()));
  }
  int width(int slot) const { return images_.at(static_cast<std::size_t>(slot)).width; }
  int height(int slot) const { return images_.at(static_cast<std::size_t>(slot)).height; }
  double ms() const { return ms_; }

  // The pixel probe at (x, y) of the last "render" view, as JSON text.
  std::string probe(int x, int y) const { return glint::web::probe(scene_, probe_image_, x, y).dump(); }

  // Every value of the current scene, defaults included (the controls show them).
  std::string values() const { return scene_values(scene_).dump(); }

  // The BRDF lobe of object i's front material in the plane of incidence,
  // as `glint brdf` plots it: f_r at `steps` + 1 angles theta_out from -90 to
  // 90 degrees, per channel, with w_in at theta_in degrees on the left
  // (N = +y). With `cosine`, times N.L.
  std::string lobe(int object, float theta_in, bool cosine, int steps) const {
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
      r.push_back(number(f.r)), g.push_back(number(f.g)), b.push_back(number(f.b));
    }
    return Json{{"r", r}, {"g", g}, {"b", b}, {"thetaIn", number(theta_in)}}.dump();
  }

 private:
  glint::Scene read(const Json& doc, const std::string& file, glint::MeshCache& cache) const {
    // The library's reader, from the document's text: exactly what
    // `glint render` reads from the saved file.
    return glint::parse_scene(doc.dump(), file, {}, nullptr, std::size_t{1} << 30, &cache);
  }

  void commit(Json doc, std::string file, glint::Scene scene, glint::MeshCache cache) {
    doc_ = std::move(doc), file_ = std::move(file), scene_ = std::move(scene), cache_ = std::move(cache);
  }

  Json doc_ = Json::object();
  std::string file_;
  glint::Scene scene_;
  mutable glint::MeshCache cache_;
  glint::Renderer renderer_;
  std::array<glint::Image, 8> images_;
  glint::Image probe_image_;  // the last render of the scene itself
  std::vector<std::uint8_t> rgba_;
  double ms_ = 0;
};

std::string version() { return glint::version(); }

// The material presets, name and material, as JSON text.
std::string presets() {
  Json out = Json::array();
  for (const glint::MaterialPreset& p : glint::material_presets())
    out.push_back({{"name", std::string(p.name)}, {"description", std::string(p.description)},
                   {"material", material_json(p.material)}});
  return out.dump();
}

}  // namespace

EMSCRIPTEN_BINDINGS(glint) {
  emscripten::function("version", &version);
  emscripten::function("presets", &presets);
  emscripten::class_<Explorer>("Explorer")
      .constructor<>()
      .function("load", &Explorer::load)
      .function("loadModel", &Explorer::load_model)
      .function("set", &Explorer::set)
      .function("scene", &Explorer::scene)
      .function("file", &Explorer::file)
      .function("render", &Explorer::render)
      .function("difference", &Explorer::difference)
      .function("pixels", &Explorer::pixels)
      .function("rgb", &Explorer::rgb)
      .function("width", &Explorer::width)
      .function("height", &Explorer::height)
      .function("ms", &Explorer::ms)
      .function("probe", &Explorer::probe)
      .function("values", &Explorer::values)
      .function("lobe", &Explorer::lobe);
}
