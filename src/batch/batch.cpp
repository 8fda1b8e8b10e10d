// glint::batch: manifests read and checked, shards, items rendered on a pool
// of threads sharing their meshes, and the report.
#include "glint/batch.hpp"

#include "glint/image.hpp"
#include "glint/models.hpp"
#include "glint/render.hpp"
#include "glint/spectral.hpp"
#include "platform/platform.hpp"
#include "scene/scene_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace glint::batch {

using Json = nlohmann::json;
namespace fs = std::filesystem;

bool is_model(const fs::path& path) { return is_model_file(path); }

std::optional<std::size_t> parse_size(std::string_view text) {
  const std::string s(text);
  std::size_t pos = 0;
  double value = 0;
  try {
    value = std::stod(s, &pos);
  } catch (...) {
    return std::nullopt;
  }
  const std::string unit = s.substr(pos);
  double scale = 0;
  if (unit.empty() || unit == "B")
    scale = 1;
  else if (unit == "K" || unit == "k" || unit == "KiB")
    scale = 1024.0;
  else if (unit == "M" || unit == "MiB")
    scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "GiB")
    scale = 1024.0 * 1024 * 1024;
  if (!(scale > 0) || !(value > 0) || !(value * scale <= 1e18)) return std::nullopt;
  return static_cast<std::size_t>(value * scale);
}

ItemOptions merged(const ItemOptions& above, const ItemOptions& below) {
  ItemOptions o = above;
  if (!o.width) o.width = below.width;
  if (!o.height) o.height = below.height;
  if (!o.samples) o.samples = below.samples;
  if (!o.model) o.model = below.model;
  if (!o.shading) o.shading = below.shading;
  if (!o.color) o.color = below.color;
  if (!o.up) o.up = below.up;
  if (!o.view) o.view = below.view;
  if (!o.crease) o.crease = below.crease;
  if (!o.max_memory) o.max_memory = below.max_memory;
  return o;
}

std::string_view to_string(Status status) noexcept {
  switch (status) {
    case Status::ok:
      return "ok";
    case Status::skipped:
      return "skipped";
    case Status::failed:
      return "failed";
    case Status::not_run:
      return "not run";
  }
  return "?";
}

namespace {

std::string where(const fs::path& file, std::size_t line, std::size_t column) {
  return file.string() + ":" + std::to_string(line) + ":" + std::to_string(std::max<std::size_t>(column, 1)) + ": ";
}

// A line's error, raised while reading it.
struct LineError {
  std::size_t column;
  std::string message;
};

[[noreturn]] void fail(std::string message, std::size_t column = 0) { throw LineError{column, std::move(message)}; }

// s with each byte that is not part of UTF-8 replaced by '?' (an error may
// quote a file's bytes; reports and Dask's tasks are JSON).
std::string utf8(std::string s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    std::uint32_t code = n == 1 ? c : n == 2 ? c & 0x1Fu : n == 3 ? c & 0x0Fu : c & 0x07u;
    for (std::size_t k = 1; n > 0 && k < n; ++k) {
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) {
        n = 0;
        break;
      }
      code = (code << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3Fu);
    }
    // Overlong forms, UTF-16 surrogates and code points past U+10FFFF are not UTF-8 either.
    static constexpr std::uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (n > 1 && (code < least[n] || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF)) n = 0;
    if (n == 0) {
      s[i++] = '?';
      continue;
    }
    i += n;
  }
  return s;
}

// JSON text; bytes that are not UTF-8 (in an error quoting a file) become U+FFFD.
std::string dump(const Json& j, int indent = -1) { return j.dump(indent, ' ', false, Json::error_handler_t::replace); }

std::string type_of(const Json& j) {
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

const std::string& string_at(const Json& j, const std::string& path) {
  if (!j.is_string()) fail("expected a string, found " + type_of(j) + " at " + path);
  return j.get_ref<const std::string&>();
}

int integer_at(const Json& j, const std::string& path, int lo, int hi) {
  if (!j.is_number_integer() && !(j.is_number_float() && std::floor(j.get<double>()) == j.get<double>()))
    fail("expected an integer, found " + type_of(j) + " at " + path);
  const double v = j.get<double>();
  if (v < lo || v > hi)
    fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], found " + dump(j) + " at " + path);
  return static_cast<int>(v);
}

ItemOptions read_options(const Json& j) {
  if (!j.is_object()) fail("expected an object, found " + type_of(j) + " at options");
  ItemOptions o;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const std::string path = "options." + key;
    const Json& v = it.value();
    if (key == "width")
      o.width = integer_at(v, path, 1, 1 << 20);
    else if (key == "height")
      o.height = integer_at(v, path, 1, 1 << 20);
    else if (key == "samples")
      o.samples = integer_at(v, path, 1, 64);
    else if (key == "model")
      o.model = string_at(v, path);
    else if (key == "shading")
      o.shading = string_at(v, path);
    else if (key == "color")
      o.color = string_at(v, path);
    else if (key == "up")
      o.up = string_at(v, path);
    else if (key == "view")
      o.view = string_at(v, path);
    else if (key == "crease") {
      if (!v.is_number() || !(v.get<double>() >= 0 && v.get<double>() <= 180))
        fail("expected degrees in [0, 180], found " + dump(v) + " at " + path);
      o.crease = v.get<float>();
    } else if (key == "maxMemory") {
      std::optional<std::size_t> bytes;
      if (v.is_string()) bytes = parse_size(v.get<std::string>());
      if (v.is_number() && v.get<double>() >= 1 && v.get<double>() <= 1e18) bytes = v.get<std::size_t>();
      if (!bytes) fail("expected a size such as \"512MiB\" or a number of bytes, found " + dump(v) + " at " + path);
      o.max_memory = bytes;
    } else {
      fail("unknown key '" + key +
           "' (width, height, samples, model, shading, color, up, view, crease, maxMemory) at " + path);
    }
  }
  return o;
}

std::vector<SceneOverride> read_overrides(const Json& j) {
  if (!j.is_object()) fail("expected an object of JSON paths to values, found " + type_of(j) + " at overrides");
  std::vector<SceneOverride> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key().empty()) fail("an empty JSON path at overrides");
    out.push_back({it.key(), dump(it.value())});
  }
  return out;
}

// `name` lexically under the output folder, or a LineError.
fs::path checked_output(const std::string& name, const fs::path& outdir) {
  if (name.empty()) fail("an empty output");
  if (name.find('\0') != std::string::npos) fail("output has a NUL byte");
  const fs::path p(name);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory())
    fail("output '" + name + "' is outside the output folder (an absolute path); give it relative to the folder");
  const fs::path normal = p.lexically_normal();
  for (const auto& part : normal)
    if (part == "..") fail("output '" + name + "' leaves the output folder ('..')");
  if (normal.empty() || normal == "." || !normal.has_filename()) fail("output '" + name + "' names a folder");
  if (!is_image_path(normal)) fail("output '" + name + "': unknown image format (use .png or .ppm)");
  return outdir / normal;
}

// A plain line's output: its input's path from the manifest's folder where
// the input is inside it, else its file name; as .png.
std::string derived_output(const fs::path& input, const fs::path& base) {
  fs::path rel = input.lexically_normal().lexically_relative(base.empty() ? fs::path(".") : base.lexically_normal());
  bool inside = !rel.empty();
  for (const auto& part : rel)
    if (part == "..") inside = false;
  if (!inside || input.is_absolute() != base.is_absolute()) rel = input.filename();
  rel.replace_extension(".png");
  return rel.generic_string();
}

bool has_wildcard(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

// Whether s is UTF-8 (JSON, and so the report and Dask's tasks, carry nothing else).
bool is_utf8(std::string_view s) { return utf8(std::string(s)) == s; }

}  // namespace

Manifest parse_manifest(std::string_view text, const fs::path& file, const fs::path& outdir,
                        const std::function<std::vector<std::string>(const std::string&)>& expand) {
  const std::string name = file.string();
  if (text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') || (text[0] == '\xFE' && text[1] == '\xFF')))
    throw InputError(name, "not a text manifest (UTF-16 or UTF-32); save it as UTF-8");
  if (text.find('\0') != std::string_view::npos) throw InputError(name, "not a text manifest (it has NUL bytes)");
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const fs::path base = file.parent_path();
  Manifest m;
  m.file = file;
  m.outdir = outdir;
  std::map<std::string, std::size_t> writers;  // output -> the line that writes it
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    const std::size_t last = line.find_last_not_of(" \t");
    const std::string content(line.substr(first, last - first + 1));

    std::vector<Item> items;
    Item item;
    item.line = line_no;
    try {
      if (!is_utf8(content)) fail("not UTF-8 text (file names too must be UTF-8 here)", first + 1);
      if (content[0] == '{') {
        Json j;
        try {
          j = scene_io::parse_json(content, "");  // a syntax error, or a value JSON cannot hold (1e999)
        } catch (const InputError& e) {
          std::string what = e.what();
          if (what.rfind("invalid JSON: ", 0) == 0) what = what.substr(14);
          fail("not JSON: " + what, first + static_cast<std::size_t>(std::max(e.column(), 1)));
        }
        if (!j.is_object()) fail("expected a JSON object, found " + type_of(j), first + 1);
        for (auto it = j.begin(); it != j.end(); ++it)
          if (it.key() != "input" && it.key() != "output" && it.key() != "options" && it.key() != "overrides")
            fail("unknown key '" + it.key() + "' (input, output, options, overrides)", first + 1);
        if (!j.contains("input")) fail("missing key 'input' (the scene file or model to render)", first + 1);
        item.input = string_at(j["input"], "input");
        if (item.input.empty()) fail("an empty input at input", first + 1);
        if (j.contains("options")) item.options = read_options(j["options"]);
        if (j.contains("overrides")) item.overrides = read_overrides(j["overrides"]);
        item.input_path = base / item.input;
        item.output = j.contains("output") ? string_at(j["output"], "output") : derived_output(item.input, {});
        if (j.contains("output") && j["output"].get_ref<const std::string&>().empty())
          fail("an empty output at output", first + 1);
        items.push_back(std::move(item));
      } else {
        const fs::path pattern = base / content;
        std::vector<std::string> matches;
        if (has_wildcard(content)) {
          matches = expand ? expand(pattern.string()) : platform::glob(pattern.string());
          if (matches.empty()) fail("no file matches '" + content + "'", first + 1);
        } else {
          matches.push_back(pattern.string());
        }
        for (const std::string& match : matches) {
          Item each = item;
          each.input_path = match;
          each.input = fs::path(match).lexically_relative(base.empty() ? fs::path(".") : base).generic_string();
          if (each.input.empty()) each.input = match;
          each.output = derived_output(fs::path(match), base);
          items.push_back(std::move(each));
        }
      }
      for (Item& each : items) {
        try {
          each.outdir = outdir;
          each.output_path = checked_output(each.output, outdir);
          const std::string key = each.output_path.lexically_normal().generic_string();
          if (const auto it = writers.find(key); it != writers.end())
            fail("output '" + each.output + "' is also line " + std::to_string(it->second) + "'s");
          writers[key] = line_no;
        } catch (const LineError& e) {
          each.error = utf8(where(file, line_no, first + 1) + e.message);
        }
        m.items.push_back(std::move(each));
      }
    } catch (const LineError& e) {
      item.error = utf8(where(file, line_no, e.column > 0 ? e.column : first + 1) + e.message);
      m.items.push_back(std::move(item));
    } catch (const InputError& e) {
      item.error = utf8(where(file, line_no, first + 1) + e.what());
      m.items.push_back(std::move(item));
    }
  }
  if (m.items.empty()) throw InputError(name, "has no items (lines of files, globs or JSON objects)");
  return m;
}

Manifest read_manifest(const fs::path& manifest, const fs::path& outdir) {
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec))
    throw InputError(manifest.string(), fs::exists(manifest, ec) ? "not a regular file" : "cannot open the manifest");
  std::ifstream in(manifest, std::ios::binary);
  if (!in) throw InputError(manifest.string(), "cannot open the manifest");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(manifest.string(), "cannot read the manifest");
  return parse_manifest(text.str(), manifest, outdir);
}

std::pair<std::size_t, std::size_t> parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  auto number = [&](std::string_view s) -> std::optional<std::size_t> {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string_view::npos) return {};
    return std::stoul(std::string(s));
  };
  const auto k = slash == std::string_view::npos ? std::nullopt : number(text.substr(0, slash));
  const auto n = slash == std::string_view::npos ? std::nullopt : number(text.substr(slash + 1));
  if (!k || !n || *n == 0 || *k >= *n)
    throw InputError("", "--shard: '" + std::string(text) + "' is not K/N with 0 <= K < N (such as 0/4)");
  return {*k, *n};
}

std::vector<Item> shard(const std::vector<Item>& items, std::size_t k, std::size_t n) {
  std::vector<Item> out;
  for (std::size_t i = k; i < items.size(); i += n) out.push_back(items[i]);
  return out;
}

namespace {

Json options_json(const ItemOptions& o) {
  Json j = Json::object();
  if (o.width) j["width"] = *o.width;
  if (o.height) j["height"] = *o.height;
  if (o.samples) j["samples"] = *o.samples;
  if (o.model) j["model"] = *o.model;
  if (o.shading) j["shading"] = *o.shading;
  if (o.color) j["color"] = *o.color;
  if (o.up) j["up"] = *o.up;
  if (o.view) j["view"] = *o.view;
  if (o.crease) j["crease"] = *o.crease;
  if (o.max_memory) j["maxMemory"] = *o.max_memory;
  return j;
}

}  // namespace

ItemOptions options_from_json(std::string_view text) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError("", std::string("options: not JSON: ") + e.what());
  }
  try {
    return read_options(j);
  } catch (const LineError& e) {
    throw InputError("", e.message);
  }
}

std::string to_json(const Item& item) {
  Json j{{"line", item.line},
         {"input", item.input},
         {"inputPath", item.input_path.string()},
         {"output", item.output},
         {"outputPath", item.output_path.string()},
         {"outdir", item.outdir.string()},
         {"options", options_json(item.options)},
         {"error", item.error}};
  Json overrides = Json::array();
  for (const SceneOverride& o : item.overrides) overrides.push_back({o.path, o.value});
  j["overrides"] = overrides;
  return dump(j);
}

Item item_from_json(std::string_view text) {
  try {
    const Json j = Json::parse(text);
    Item item;
    item.line = j.at("line").get<std::size_t>();
    item.input = j.at("input").get<std::string>();
    item.input_path = j.at("inputPath").get<std::string>();
    item.output = j.at("output").get<std::string>();
    item.output_path = j.at("outputPath").get<std::string>();
    item.outdir = j.at("outdir").get<std::string>();
    item.error = j.at("error").get<std::string>();
    try {
      item.options = read_options(j.at("options"));
    } catch (const LineError& e) {
      throw InputError("", "an item: " + e.message);
    }
    for (const Json& o : j.at("overrides"))
      item.overrides.push_back({o.at(0).get<std::string>(), o.at(1).get<std::string>()});
    return item;
  } catch (const Json::exception& e) {
    throw InputError("", std::string("not an item: ") + e.what());
  }
}

// Meshes by file, normal options and cap; the first caller loads, the others wait.
struct MeshStore::State {
  std::mutex mutex;
  std::map<std::string, std::shared_future<std::shared_ptr<const Mesh>>> meshes;
  std::size_t loads = 0;
};

MeshStore::MeshStore() : state_(std::make_unique<State>()) {}
MeshStore::~MeshStore() = default;

std::size_t MeshStore::loads() const noexcept {
  std::lock_guard lock(state_->mutex);
  return state_->loads;
}

std::shared_ptr<const Mesh> MeshStore::get(const fs::path& path, Warnings* warnings, std::size_t max_bytes,
                                           const NormalOptions& normals) {
  std::error_code ec;
  const std::string key = fs::weakly_canonical(path, ec).string() + "\n" + std::to_string(int(normals.weighting)) +
                          "/" + std::to_string(normals.crease_angle) + "/" + std::to_string(normals.faceted) + "/" +
                          std::to_string(max_bytes);
  std::promise<std::shared_ptr<const Mesh>> promise;
  std::shared_future<std::shared_ptr<const Mesh>> future;
  bool mine = false;
  {
    std::lock_guard lock(state_->mutex);
    auto it = state_->meshes.find(key);
    if (it == state_->meshes.end()) {
      future = promise.get_future().share();
      state_->meshes.emplace(key, future);
      ++state_->loads;
      mine = true;
    } else {
      future = it->second;
    }
  }
  if (mine) {
    try {
      promise.set_value(std::make_shared<const Mesh>(load_model(path, warnings, max_bytes, normals)));
    } catch (...) {
      promise.set_exception(std::current_exception());
      std::lock_guard lock(state_->mutex);
      state_->meshes.erase(key);  // a later caller tries again (the file may be fixed by then)
    }
  }
  return future.get();
}

namespace {

fs::file_time_type newest_input(const Item& item) {
  fs::file_time_type newest = fs::last_write_time(item.input_path);
  if (is_model(item.input_path)) return newest;
  // A scene's meshes count too.
  try {
    const Json j = Json::parse(read_scene_text(item.input_path));
    if (j.contains("objects") && j["objects"].is_array())
      for (const Json& o : j["objects"])
        if (o.is_object() && o.contains("mesh") && o["mesh"].is_string()) {
          std::error_code ec;
          const auto t = fs::last_write_time(item.input_path.parent_path() / o["mesh"].get<std::string>(), ec);
          if (!ec) newest = std::max(newest, t);
        }
  } catch (...) {
    return fs::file_time_type::max();  // unreadable: render it, and report why
  }
  return newest;
}

}  // namespace

bool up_to_date(const Item& item) {
  std::error_code ec;
  const auto out = fs::last_write_time(item.output_path, ec);
  if (ec) return false;
  try {
    return out >= newest_input(item);
  } catch (const fs::filesystem_error&) {
    return false;
  }
}

void set_render_options(const ItemOptions& o, const std::string& prefix, RenderOptions& r) {
  if (o.samples && *o.samples != 1 && *o.samples != 4)
    throw InputError("",
                     prefix + "samples: " + std::to_string(*o.samples) + " is not 1 or 4 (4: OpenGL multisampling)");
  r.samples = o.samples;
  if (o.model) {
    r.model = illumination_model_from_string(*o.model);
    if (!r.model)
      throw InputError(
          "", prefix + "model: unknown model '" + *o.model + "' (emissive, ambient, lambert, blinn-phong, phong)");
  }
  if (o.shading) {
    r.shading = shading_from_string(*o.shading);
    if (!r.shading)
      throw InputError("", prefix + "shading: unknown shading '" + *o.shading + "' (flat, gouraud, phong, normals)");
  }
  if (o.color) {
    r.color = color_mode_from_string(*o.color);
    if (!r.color) throw InputError("", prefix + "color: unknown color '" + *o.color + "' (rgb, spectral)");
    if (*r.color == ColorMode::spectral) try {
        (void)spectrum_xyz(Spectrum{{560.0f}, {1.0f}});
      } catch (const InputError& e) {
        throw InputError("", prefix + "color spectral needs the CIE tables: " + e.describe());
      }
  }
}

namespace {

// The item's render options, or an InputError naming the option.
RenderOptions render_options_of(const ItemOptions& o, int threads) {
  RenderOptions r;
  r.width = o.width, r.height = o.height;
  set_render_options(o, "options.", r);
  r.max_memory = o.max_memory.value_or(std::size_t{4} << 30);
  r.threads = threads;
  return r;
}

Scene item_scene(const Item& item, const ItemOptions& o, MeshStore& meshes, Warnings& warnings) {
  const std::size_t max_bytes = o.max_memory.value_or(std::size_t{4} << 30);
  if (is_model(item.input_path)) {
    if (!item.overrides.empty())
      throw InputError(item.input, "overrides need a scene file (.json); this is a model", 0, 0,
                       item.overrides.front().path);
    Framing framing;
    if (o.up) {
      const auto axis = axis_from_string(*o.up);
      if (!axis) throw InputError("", "options.up: '" + *o.up + "' is not an axis (+X, -X, +Y, -Y, +Z, -Z)");
      framing.up = *axis;
    }
    if (o.view) {
      const auto view = view_from_string(*o.view);
      if (!view)
        throw InputError("",
                         "options.view: unknown view '" + *o.view + "' (iso, front, back, left, right, top, bottom)");
      framing.view = *view;
    }
    // One side alone keeps the framed scene's 16:9 (glint::render_size).
    if (o.width && o.height) framing.aspect = static_cast<float>(*o.width) / static_cast<float>(*o.height);
    NormalOptions normals;
    normals.crease_angle = o.crease.value_or(model_crease_angle);
    std::error_code ec;
    if (!fs::is_regular_file(item.input_path, ec)) throw InputError(item.input, "cannot open the model");
    return scene_for_model(meshes.get(item.input_path, &warnings, max_bytes, normals), framing);
  }
  for (const auto& [key, given] : {std::pair{"up", o.up.has_value()}, std::pair{"view", o.view.has_value()},
                                   std::pair{"crease", o.crease.has_value()}})
    if (given)
      throw InputError("", std::string("options.") + key +
                               " frames a bare model (a model file: .obj, .stl, .ply, .gltf, ...); " + item.input +
                               " is a scene with its own camera");
  MeshCache cache;
  cache.load = [&meshes](const fs::path& path, Warnings* w, std::size_t bytes, const NormalOptions& normals) {
    return meshes.get(path, w, bytes, normals);
  };
  return load_scene(item.input_path, item.overrides, &warnings, max_bytes, &cache);
}

}  // namespace

Result run_item(const Item& item, const ItemOptions& defaults, bool force, MeshStore& meshes, int threads,
                Renderer* renderer) {
  const auto start = std::chrono::steady_clock::now();
  Result result;
  auto finish = [&](Status status) {
    result.status = status;
    result.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  if (!item.error.empty()) {
    result.error = item.error;
    return finish(Status::failed);
  }
  try {
    if (!force && up_to_date(item)) return finish(Status::skipped);
    const ItemOptions o = merged(item.options, defaults);
    const RenderOptions options = render_options_of(o, threads);
    const Scene scene = item_scene(item, o, meshes, result.warnings);
    const Image image = renderer ? renderer->render(scene, options) : render(scene, options);
    std::error_code ec;
    fs::create_directories(item.output_path.parent_path(), ec);
    // The output's folder, symbolic links followed, must still be inside the output folder.
    const fs::path folder = fs::weakly_canonical(item.output_path.parent_path(), ec);
    const fs::path root = fs::weakly_canonical(item.outdir.empty() ? fs::path(".") : item.outdir, ec);
    const auto [r, f] = std::mismatch(root.begin(), root.end(), folder.begin(), folder.end());
    if (ec || r != root.end())
      throw InputError("", "output '" + item.output + "' leaves the output folder through a symbolic link");
    write_image(image, item.output_path, 1);
    return finish(Status::ok);
  } catch (const InputError& e) {
    result.error = (e.file().empty() ? item.input + ": " : std::string()) + e.describe();
  } catch (const std::bad_alloc&) {
    result.error = item.input + ": out of memory";
  } catch (const std::exception& e) {
    result.error = item.input + ": " + e.what();
  }
  result.error = utf8(std::move(result.error));
  for (std::string& w : result.warnings) w = utf8(std::move(w));
  return finish(Status::failed);
}

std::vector<Result> run(const std::vector<Item>& items, const RunOptions& options) {
  std::vector<Result> results(items.size());
  MeshStore meshes;
  std::mutex done_mutex;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    Renderer renderer;  // each thread's buffers, kept from item to item
    for (;;) {
      if (options.stop && options.stop->load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= items.size()) return;
      Result r = run_item(items[i], options.defaults, options.force, meshes, 1, &renderer);
      std::lock_guard lock(done_mutex);
      results[i] = std::move(r);
      if (options.on_done) options.on_done(i, results[i]);
    }
  };
#if GLINT_THREADS
  const int n = std::max(
      1, std::min<int>(options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency()),
                       static_cast<int>(std::min<std::size_t>(items.size(), 1024))));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
#else
  worker();
#endif
  return results;
}

std::string report(const Manifest& manifest, const std::vector<Item>& items, const std::vector<Result>& results,
                   std::string_view shard_text, double seconds) {
  Json j;
  j["manifest"] = manifest.file.string();
  j["outdir"] = manifest.outdir.string();
  j["shard"] = shard_text.empty() ? Json(nullptr) : Json(std::string(shard_text));
  j["seconds"] = std::round(seconds * 1000) / 1000;
  std::map<std::string, std::size_t> counts{{"ok", 0}, {"skipped", 0}, {"failed", 0}, {"not run", 0}};
  Json list = Json::array();
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Result& r = i < results.size() ? results[i] : Result{};
    Json e{{"line", items[i].line},
           {"input", items[i].input},
           {"output", items[i].output},
           {"status", std::string(to_string(r.status))},
           {"ms", std::round(r.ms * 100) / 100}};
    if (!r.error.empty()) e["error"] = r.error;
    if (!r.warnings.empty()) e["warnings"] = r.warnings;
    list.push_back(std::move(e));
    ++counts[std::string(to_string(r.status))];
  }
  j["counts"] = {{"items", items.size()},
                 {"ok", counts["ok"]},
                 {"skipped", counts["skipped"]},
                 {"failed", counts["failed"]},
                 {"not_run", counts["not run"]}};
  j["items"] = std::move(list);
  return dump(j, 1) + "\n";
}

std::string report_name(std::optional<std::pair<std::size_t, std::size_t>> s) {
  if (!s) return "batch-report.json";
  return "batch-report-" + std::to_string(s->first) + "-of-" + std::to_string(s->second) + ".json";
}

void remove_stale_temporaries(const std::vector<Item>& items) {
  std::map<fs::path, std::vector<std::string>> by_folder;
  for (const Item& item : items)
    if (!item.output_path.empty()) by_folder[item.output_path.parent_path()].push_back(item.output_path.filename());
  for (auto& [folder, names] : by_folder) {
    std::sort(names.begin(), names.end());
    std::error_code ec;
    for (fs::directory_iterator it(folder.empty() ? fs::path(".") : folder, ec), end; !ec && it != end;
         it.increment(ec)) {
      const std::string f = it->path().filename().string();
      // `.NAME.XXXXXX` (6 or 16 characters): platform::create_temporary's names.
      const std::size_t dot = f.rfind('.');
      if (f.size() < 2 || f[0] != '.' || dot == 0 || dot == std::string::npos) continue;
      const std::size_t tail = f.size() - dot - 1;
      if (tail != 6 && tail != 16) continue;
      if (!std::binary_search(names.begin(), names.end(), f.substr(1, dot - 1))) continue;
      fs::remove(it->path(), ec);
    }
  }
}

}  // namespace glint::batch
