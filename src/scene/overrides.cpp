// Overrides (-D PATH=VALUE): a scene key set by its JSON path in the
// document before the scene is read from it.
#include "scene/scene_io.hpp"

namespace glint {
namespace scene_io {
namespace {

// The value of an override: JSON when it parses as JSON, else a bare string
// (so that `model=phong` needs no quotes).
Json override_value(const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const Json::exception&) {
    return Json(text);
  }
}

// Whether a JSON path names an object's material or back material.
bool is_material_slot(const std::string& where) {
  for (const std::string_view key : {".material", ".backMaterial"})
    if (where.size() > key.size() && where.compare(where.size() - key.size(), key.size(), key) == 0 &&
        where.rfind("objects[", 0) == 0)
      return true;
  return false;
}

}  // namespace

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
      if (index >= at->size()) fail("no element " + digits + ": the array has " + std::to_string(at->size()), where);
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
      // A material given by name (a preset or one of `materials`): this
      // object's own material from now on, the named one as its base.
      if (at->is_string() && is_material_slot(where)) *at = Json{{"base", *at}};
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

}  // namespace scene_io

SceneOverride parse_override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("", "'" + assignment + "' is not PATH=VALUE (e.g. objects[0].material.shininess=40)");
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

}  // namespace glint
