// Reading scene files: the JSON reader every part of a scene is read through
// (each failure names the file and the JSON path, with a did-you-mean for a
// likely typo), and the parts of scene.cpp's assembly that live apart:
//   reader.cpp     the reader's helpers and the JSON parser (line:col errors)
//   overrides.cpp  -D PATH=VALUE overrides, applied to the JSON document
//   shapes.cpp     generated shapes (sphere, torus, ..., revolve, teapot)
//   scene.cpp      camera, lights, materials, objects: the Scene itself
#pragma once

#include "glint/error.hpp"
#include "glint/mesh.hpp"
#include "glint/scene.hpp"
#include "glint/texture.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glint::scene_io {

using Json = nlohmann::json;

// Edits (insertions, deletions, substitutions; case ignored) from a to b.
std::size_t edit_distance(std::string_view a, std::string_view b);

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
std::string suggestion(std::string_view word, std::initializer_list<std::string_view> choices);

// "a string", "an array", ...: what a JSON value is, for messages.
const char* type_name(const Json& j);

// Reads one JSON value, knowing where it is; every failure names the file and path.
class Reader {
 public:
  Reader(std::string file, const std::filesystem::path& base, std::size_t max_texture_pixels = SIZE_MAX)
      : file_(std::move(file)), base_(base), max_texture_pixels_(max_texture_pixels) {}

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

  // The texture file at `path` (relative to the scene file), each file read once.
  std::shared_ptr<const Texture> texture(const Json& j, const std::string& path) const {
    const std::string& name = string(j, path);
    if (name.empty()) fail(path, "must name an image file (PNG or JPEG)");
    const std::filesystem::path file = resolve(name);
    auto& loaded = textures_[file];
    if (loaded) return loaded;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail(path, "cannot open texture file '" + file.string() + "'");
    try {
      loaded = load_texture(file, max_texture_pixels_);
    } catch (const InputError& e) {
      fail(path, "texture " + e.describe());
    }
    return loaded;
  }

  static std::string format(float v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  std::string file_;
  std::filesystem::path base_;
  std::size_t max_texture_pixels_;
  mutable std::map<std::filesystem::path, std::shared_ptr<const Texture>> textures_;
};

// The JSON document of a scene file, or InputError with line:col.
Json parse_json(const std::string& text, const std::string& name);

// Sets the value at an override's path in the document, creating missing
// object keys on the way; InputError names the path where it cannot.
void apply_override(Json& root, const SceneOverride& o, const std::string& file);

// A generated shape `kind` from its parameters, each optional with a default.
Mesh read_shape(const Reader& r, const std::string& kind, const Json& j, const std::string& path,
                std::size_t max_mesh_bytes);

}  // namespace glint::scene_io
