// Scene file parsing and validation (contract version 1).
#include "glint/scene.hpp"

#include "glint/presets.hpp"

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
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

using Json = nlohmann::json;

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same =
          std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The closest of `choices` to `word`, when it is close enough to be a typo.
// `prefix` is written before the suggested name ("preset:").
template <class Names>
std::string suggestion(std::string_view word, const Names& choices, std::string_view prefix = {}) {
  std::string_view best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& choice : choices) {
    const std::string_view c(choice);
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  return best.empty() ? std::string() : " (did you mean '" + std::string(prefix) + std::string(best) + "'?)";
}
std::string suggestion(std::string_view word, std::initializer_list<std::string_view> choices) {
  return suggestion<std::initializer_list<std::string_view>>(word, choices);
}

const char* type_name(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::discarded:
      return "nothing";
    default:
      return "a number";
  }
}

// Reads one JSON value, knowing where it is; every failure names the file and path.
class Reader {
 public:
  Reader(std::string file, const std::filesystem::path& base) : file_(std::move(file)), base_(base) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(file_, message, 0, 0, path);
  }

  void expect_object(const Json& j, const std::string& path, std::initializer_list<std::string_view> keys) const {
    if (!j.is_object()) fail(path, std::string("expected an object, found ") + type_name(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(keys.begin(), keys.end(), it.key()) != keys.end()) continue;
      fail(join(path, it.key()), "unknown key '" + it.key() + "'" + suggestion(it.key(), keys));
    }
  }

  static std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }
  static std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

  float number(const Json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, std::string("expected a number, found ") + type_name(j));
    const double v = j.get<double>();
    if (!std::isfinite(v) || std::fabs(v) > 3.0e38) fail(path, "number out of range");
    return static_cast<float>(v);
  }

  float number_at_least(const Json& j, const std::string& path, float min) const {
    const float v = number(j, path);
    if (v < min) fail(path, "must be >= " + format(min) + ", found " + format(v));
    return v;
  }

  int integer(const Json& j, const std::string& path, long min, long max) const {
    if (!j.is_number_integer()) fail(path, std::string("expected an integer, found ") + type_name(j));
    const long v = j.is_number_unsigned() ? static_cast<long>(std::min<std::uint64_t>(j.get<std::uint64_t>(), 1u << 31))
                                          : j.get<long>();
    if (v < min || v > max)
      fail(path, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " + std::to_string(v));
    return static_cast<int>(v);
  }

  bool boolean(const Json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, std::string("expected true or false, found ") + type_name(j));
    return j.get<bool>();
  }

  const std::string& string(const Json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, std::string("expected a string, found ") + type_name(j));
    return j.get_ref<const std::string&>();
  }

  // One of the named values; otherwise an error that lists them, with a suggestion.
  template <class E>
  E choice(const Json& j, const std::string& path, std::initializer_list<std::pair<std::string_view, E>> values) const {
    const std::string& given = string(j, path);
    std::vector<std::string_view> names;
    std::string list;
    for (const auto& [name, value] : values) {
      if (name == given) return value;
      list += (names.empty()                       ? ""
               : names.size() + 1 == values.size() ? " or "
                                                   : ", ") +
              ("\"" + std::string(name) + "\"");
      names.push_back(name);
    }
    fail(path, "must be " + list + ", found \"" + given + "\"" + suggestion(given, names));
  }

  // An array of `min`..`max` numbers.
  std::vector<float> numbers(const Json& j, const std::string& path, std::size_t min, std::size_t max) const {
    const std::string want = min == max ? std::to_string(min) : std::to_string(min) + " or " + std::to_string(max);
    if (!j.is_array()) fail(path, "expected an array of " + want + " numbers, found " + type_name(j));
    if (j.size() < min || j.size() > max)
      fail(path, "expected " + want + " numbers, found " + std::to_string(j.size()));
    std::vector<float> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(number(j[i], index(path, i)));
    return out;
  }

  Vec3 vec3(const Json& j, const std::string& path) const {
    const auto v = numbers(j, path, 3, 3);
    return {v[0], v[1], v[2]};
  }

  Color color(const Json& j, const std::string& path) const {
    const auto v = numbers(j, path, 3, 4);
    return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
  }

  std::filesystem::path resolve(const std::string& name) const {
    const std::filesystem::path p(name);
    return p.is_absolute() ? p : base_ / p;
  }

  static std::string format(float v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  std::string file_;
  std::filesystem::path base_;
};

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

LightModel read_light_model(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path, {"ambient", "localViewer", "twoSided", "separateSpecular"});
  LightModel m;
  if (j.contains("ambient")) m.ambient = r.color(j["ambient"], path + ".ambient");
  if (j.contains("localViewer")) m.local_viewer = r.boolean(j["localViewer"], path + ".localViewer");
  if (j.contains("twoSided")) m.two_sided = r.boolean(j["twoSided"], path + ".twoSided");
  if (j.contains("separateSpecular"))
    m.separate_specular = r.boolean(j["separateSpecular"], path + ".separateSpecular");
  return m;
}

SceneLight read_light(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path,
                  {"position", "space", "ambient", "diffuse", "specular", "attenuation", "spotDirection", "spotCutoff",
                   "spotExponent", "enabled"});
  SceneLight s;
  Light& l = s.light;
  if (j.contains("position")) {
    const auto p = r.numbers(j["position"], path + ".position", 3, 4);
    l.position = {p[0], p[1], p[2], p.size() == 4 ? p[3] : 1.0f};
  }
  if (j.contains("space"))
    s.space =
        r.choice<LightSpace>(j["space"], path + ".space", {{"world", LightSpace::world}, {"eye", LightSpace::eye}});
  if (j.contains("ambient")) l.ambient = r.color(j["ambient"], path + ".ambient");
  if (j.contains("diffuse")) l.diffuse = r.color(j["diffuse"], path + ".diffuse");
  if (j.contains("specular")) l.specular = r.color(j["specular"], path + ".specular");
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
  if (j.contains("enabled")) l.enabled = r.boolean(j["enabled"], path + ".enabled");
  return s;
}

Material read_material(const Reader& r, const Json& j, const std::string& path) {
  r.expect_object(j, path, {"emission", "ambient", "diffuse", "specular", "shininess"});
  Material m;
  if (j.contains("emission")) m.emission = r.color(j["emission"], path + ".emission");
  if (j.contains("ambient")) m.ambient = r.color(j["ambient"], path + ".ambient");
  if (j.contains("diffuse")) m.diffuse = r.color(j["diffuse"], path + ".diffuse");
  if (j.contains("specular")) m.specular = r.color(j["specular"], path + ".specular");
  if (j.contains("shininess")) m.shininess = r.number_at_least(j["shininess"], path + ".shininess", 0.0f);
  return m;
}

// A material reference: a name from `materials`, or an inline material.
Material material_ref(const Reader& r, const Json& j, const std::string& path,
                      const std::map<std::string, Material>& named) {
  if (j.is_string() && j.get_ref<const std::string&>().rfind("preset:", 0) == 0) {
    const std::string preset = j.get_ref<const std::string&>().substr(7);
    if (const auto m = find_material_preset(preset)) return *m;
    std::vector<std::string_view> names;
    for (const MaterialPreset& p : material_presets()) names.push_back(p.name);
    r.fail(path, "no material preset named '" + preset + "'" + suggestion(preset, names, "preset:") +
                     "; `glint materials` lists them");
  }
  if (j.is_string()) {
    const std::string& name = j.get_ref<const std::string&>();
    const auto it = named.find(name);
    if (it != named.end()) return it->second;
    std::vector<std::string_view> names;
    for (const auto& entry : named) names.push_back(entry.first);
    r.fail(path, "no material named '" + name + "' in materials" + suggestion(name, names));
  }
  if (!j.is_object())
    r.fail(path, std::string("expected a material name or an inline material, found ") + type_name(j));
  return read_material(r, j, path);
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

// A generated shape: its parameters, each optional with a default.
Mesh read_shape(const Reader& r, const std::string& kind, const Json& j, const std::string& path,
                std::size_t max_mesh_bytes) {
  auto keys = [&](std::initializer_list<std::string_view> k) { r.expect_object(j, path, k); };
  auto positive = [&](const char* key, float fallback) {
    if (!j.contains(key)) return fallback;
    const float v = r.number(j[key], path + "." + key);
    if (!(v > 0.0f)) r.fail(path + "." + key, "must be > 0, found " + Reader::format(v));
    return v;
  };
  auto count = [&](const char* key, int fallback, int min) {
    return j.contains(key) ? r.integer(j[key], path + "." + key, min, 1 << 16) : fallback;
  };
  auto flag = [&](const char* key, bool fallback) {
    return j.contains(key) ? r.boolean(j[key], path + "." + key) : fallback;
  };
  // Refused before it is made when it would exceed the memory limit.
  auto check = [&](double vertices, double triangles) {
    if (vertices * 24.0 + triangles * 12.0 > double(max_mesh_bytes))
      r.fail(path, "the shape needs more than the memory limit of " + std::to_string(max_mesh_bytes >> 20) +
                       " MiB (--max-memory)");
  };
  if (kind == "sphere") {
    keys({"radius", "slices", "stacks"});
    const float radius = positive("radius", 1.0f);
    const int slices = count("slices", 32, 3), stacks = count("stacks", 16, 2);
    check(double(slices + 1) * (stacks + 1), 2.0 * slices * stacks);
    return make_sphere(radius, slices, stacks);
  }
  if (kind == "cube") {
    keys({"size"});
    return make_cube(positive("size", 1.0f));
  }
  if (kind == "plane") {
    keys({"size", "subdivisions"});
    const float size = positive("size", 2.0f);
    const int n = count("subdivisions", 1, 1);
    check(double(n + 1) * (n + 1), 2.0 * n * n);
    return make_plane(size, n);
  }
  if (kind == "torus") {
    keys({"major", "minor", "slices", "rings"});
    const float major = positive("major", 1.0f), minor = positive("minor", 0.25f);
    const int slices = count("slices", 48, 3), rings = count("rings", 24, 3);
    check(double(slices + 1) * (rings + 1), 2.0 * slices * rings);
    return make_torus(major, minor, slices, rings);
  }
  if (kind == "teapot") {
    keys({"subdivisions"});
    const int n = count("subdivisions", 8, 1);
    check(32.0 * (n + 1) * (n + 1), 64.0 * n * n);
    return make_teapot(n);
  }
  if (kind == "revolve") {
    keys({"profile", "curve", "segments", "samples", "angle", "creaseAngle"});
    Profile profile;
    if (j.contains("curve"))
      profile.curve = r.choice<Profile::Curve>(j["curve"], path + ".curve",
                                               {{"polyline", Profile::Curve::polyline},
                                                {"bezier", Profile::Curve::bezier},
                                                {"bspline", Profile::Curve::bspline}});
    if (!j.contains("profile")) r.fail(path, "missing key 'profile' (a list of [r, z] points)");
    const Json& points = j["profile"];
    const std::string pp = path + ".profile";
    if (!points.is_array()) r.fail(pp, std::string("expected an array of [r, z] points, found ") + type_name(points));
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto v = r.numbers(points[i], Reader::index(pp, i), 2, 2);
      if (v[0] < 0.0f)
        r.fail(Reader::index(pp, i) + "[0]", "r must be >= 0 (the half-plane), found " + Reader::format(v[0]));
      profile.points.emplace_back(v[0], v[1]);
    }
    const int segments = count("segments", 32, 1);
    profile.samples = count("samples", 16, 1);
    const float angle = j.contains("angle") ? r.number(j["angle"], path + ".angle") : 360.0f;
    if (!(angle > 0.0f && angle <= 360.0f))
      r.fail(path + ".angle", "must be in (0, 360], found " + Reader::format(angle));
    if (j.contains("creaseAngle")) {
      profile.crease_angle = r.number(j["creaseAngle"], path + ".creaseAngle");
      if (!(profile.crease_angle >= 0.0f && profile.crease_angle <= 180.0f))
        r.fail(path + ".creaseAngle", "must be in [0, 180] degrees, found " + Reader::format(profile.crease_angle));
    }
    check(2.0 * double(profile.points.size()) * profile.samples * (segments + 1),
          4.0 * double(profile.points.size()) * profile.samples * segments);
    try {
      return make_revolve(profile, segments, angle);
    } catch (const std::invalid_argument& e) {
      r.fail(pp, e.what());
    }
  }
  keys({"radius", "height", "slices", "caps"});  // cylinder, cone
  const float radius = positive("radius", 1.0f), height = positive("height", 2.0f);
  const int slices = count("slices", 32, 3);
  const bool caps = flag("caps", true);
  check(4.0 * (slices + 2), 4.0 * slices);
  return kind == "cylinder" ? make_cylinder(radius, height, slices, caps) : make_cone(radius, height, slices, caps);
}

// The JSON document of a scene file, or InputError with line:col.
Json parse_json(const std::string& text, const std::string& name) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    // e.byte is the 1-based offset of the character where parsing stopped.
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    int line = 1, col = 1;
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error while parsing value - ..."
    if (const auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    if (what.rfind("syntax error ", 0) == 0) what = what.substr(13);
    throw InputError(name, "invalid JSON: " + what, line, col);
  } catch (const Json::exception& e) {
    // Not a syntax error but a value JSON cannot hold, such as a number too
    // large for a double: "number overflow parsing '1e999'". Find it in the text.
    std::string what = e.what();
    if (const auto space = what.find("] "); space != std::string::npos) what = what.substr(space + 2);
    int line = 0, col = 0;
    const auto q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0) {
      const std::size_t at = text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string::npos) {
        line = 1, col = 1;
        for (std::size_t i = 0; i < at; ++i) text[i] == '\n' ? (++line, col = 1) : ++col;
      }
    }
    throw InputError(name, "invalid JSON: " + what, line, col);
  }
  return root;
}

// The value of an override: JSON when it parses as JSON, else a bare string
// (so that `model=phong` needs no quotes).
Json override_value(const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const Json::exception&) {
    return Json(text);
  }
}

// Sets the value at an override's path, creating missing object keys on the way.
void apply_override(Json& root, const SceneOverride& o, const std::string& file) {
  const std::string& path = o.path;
  auto fail = [&](const std::string& message, const std::string& where) {
    throw InputError(file, message, 0, 0, where.empty() ? path : where);
  };
  Json* at = &root;
  std::string where;  // the path walked so far
  std::size_t i = 0;
  if (path.empty()) fail("an override needs a JSON path (PATH=VALUE)", "");
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string digits = path.substr(i + 1, close == std::string::npos ? std::string::npos : close - i - 1);
      if (close == std::string::npos || digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        fail("not a JSON path: '[' must hold an array index, as in lights[0]", "");
      const std::size_t index = std::stoul(digits);
      if (!at->is_array())
        fail(std::string("is ") + (at->is_null() ? "not set" : type_name(*at)) + ", not an array",
             where.empty() ? "the scene" : where);
      where += "[" + digits + "]";
      if (index >= at->size())
        fail("no element " + digits + ": the array has " + std::to_string(at->size()), where);
      at = &(*at)[index];
      i = close + 1;
    } else {
      if (path[i] == '.') {
        if (where.empty() || i + 1 == path.size()) fail("not a JSON path: a '.' must stand between two keys", "");
        ++i;
      } else if (!where.empty()) {
        fail("not a JSON path: expected '.' or '[' after " + where, "");
      }
      const std::size_t end = path.find_first_of(".[", i);
      const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
      if (key.empty()) fail("not a JSON path: empty key", "");
      if (at->is_null()) *at = Json::object();  // a missing object on the way
      if (!at->is_object())
        fail(std::string("is ") + type_name(*at) + ", not an object, so it has no key '" + key + "'",
             where.empty() ? "the scene" : where);
      where += (where.empty() ? "" : ".") + key;
      at = &(*at)[key];
      i = end == std::string::npos ? path.size() : end;
    }
  }
  *at = override_value(o.value);
}

Scene read_scene(const Json& root, const std::filesystem::path& file, Warnings* warnings, std::size_t max_mesh_bytes,
                 MeshCache* cache) {
  const std::string name = file.string();
  const Reader r(name, file.parent_path());
  r.expect_object(
      root, "",
      {"width", "height", "background", "camera", "model", "shading", "lightModel", "lights", "materials", "objects"});
  Scene scene;
  if (root.contains("width")) scene.width = r.integer(root["width"], "width", 1, 1 << 20);
  if (root.contains("height")) scene.height = r.integer(root["height"], "height", 1, 1 << 20);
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
      named[it.key()] = read_material(r, it.value(), "materials." + it.key());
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
                    {"mesh", "sphere", "cube", "plane", "cylinder", "cone", "torus", "teapot", "revolve", "normals", "material",
                     "backMaterial", "transform"});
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
      obj.mesh =
          std::make_shared<const Mesh>(read_shape(r, shapes[0], o[shapes[0]], p + "." + shapes[0], max_mesh_bytes));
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
      mesh = std::make_shared<const Mesh>(load_obj(mesh_path, warnings, max_mesh_bytes, normal_options));
    }
    obj.mesh = mesh;
    if (!o.contains("material") && mesh->material) obj.material = *mesh->material;
    obj.back_material =
        o.contains("backMaterial") ? material_ref(r, o["backMaterial"], p + ".backMaterial", named) : obj.material;
    scene.objects.push_back(std::move(obj));
  }
  return scene;
}

}  // namespace

SceneOverride parse_override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("", "'" + assignment + "' is not PATH=VALUE (e.g. objects[0].material.shininess=40)");
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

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
