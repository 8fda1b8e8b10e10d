#include "glint/teach/sweep.hpp"

#include "util/threads.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace glint {
namespace {

// The last key of a path, for labels: objects[0].material.shininess -> shininess.
std::string short_name(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string assignment(const Vary& v, std::size_t i) { return vary_label(v) + " " + v.values[i]; }

std::string all_paths(const Vary& v) {
  std::string out = v.path;
  for (const std::string& p : v.with) out += "+" + p;
  return out;
}

}  // namespace

std::string vary_label(const Vary& v) {
  if (!v.label.empty()) return v.label;
  std::string out = short_name(v.path);
  for (const std::string& p : v.with) out += "+" + short_name(p);
  return out;
}

Vary parse_vary(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("", "--vary '" + text + "' is not PATH=v1,v2,... (e.g. objects[0].material.shininess=5,20,80)");
  Vary v;
  std::string keys = text.substr(0, eq);
  if (const std::size_t colon = keys.find(':'); colon != std::string::npos) {
    v.label = keys.substr(0, colon);
    keys = keys.substr(colon + 1);
    if (v.label.empty()) throw InputError("", "--vary '" + text + "': empty label before ':'");
  }
  for (std::size_t start = 0;;) {
    const std::size_t plus = keys.find('+', start);
    const std::string path = keys.substr(start, plus == std::string::npos ? std::string::npos : plus - start);
    if (path.empty())
      throw InputError("", "--vary '" + text + "': empty path (PATH+PATH=... sets several keys in lock step)");
    if (v.path.empty()) v.path = path;
    else v.with.push_back(path);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  int depth = 0;
  bool quoted = false;
  std::string current;
  for (std::size_t i = eq + 1; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' && (i == 0 || text[i - 1] != '\\')) quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted) {
      v.values.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  v.values.push_back(current);
  for (const std::string& value : v.values)
    if (value.empty()) throw InputError("", "--vary " + v.path + ": empty value in '" + text.substr(eq + 1) + "'");
  if (depth != 0 || quoted) throw InputError("", "--vary " + v.path + ": unbalanced brackets or quotes");
  return v;
}

SweepResult sweep(const std::string& text, const std::filesystem::path& file, std::span<const Vary> varies,
                  std::span<const SceneOverride> fixed, const RenderOptions& options,
                  const std::function<void(int, int)>& progress, Warnings* warnings) {
  SweepResult out;
  std::size_t total = 1;
  for (const Vary& v : varies) {
    if (v.values.empty()) throw InputError("", "--vary " + v.path + " has no values");
    total *= v.values.size();
    if (total > 10000) throw InputError("", "a sweep of more than 10000 cells");
  }
  out.columns = varies.empty() ? 1 : static_cast<int>(varies[0].values.size());
  out.rows = static_cast<int>(total) / out.columns;

  // Read every cell's scene first: errors come before any rendering.
  MeshCache meshes;
  std::vector<Scene> scenes;
  std::vector<std::vector<std::size_t>> choices;  // each cell's value of each Vary
  for (std::size_t cell = 0; cell < total; ++cell) {
    SweepCell c;
    c.overrides.assign(fixed.begin(), fixed.end());
    // Cell index: column = the first Vary, then the others with the last fastest.
    std::size_t column = cell % out.columns, row = cell / out.columns;
    std::vector<std::size_t> choice(varies.size());
    if (!varies.empty()) choice[0] = column;
    for (std::size_t k = varies.size(); k-- > 1;) {
      choice[k] = row % varies[k].values.size();
      row /= varies[k].values.size();
    }
    for (std::size_t k = 0; k < varies.size(); ++k) {
      c.overrides.push_back({varies[k].path, varies[k].values[choice[k]]});
      for (const std::string& p : varies[k].with) c.overrides.push_back({p, varies[k].values[choice[k]]});
    }
    choices.push_back(std::move(choice));
    scenes.push_back(parse_scene(text, file, c.overrides, cell == 0 ? warnings : nullptr, options.max_memory, &meshes));
    out.cells.push_back(std::move(c));
  }
  for (const Scene& s : scenes) {
    const RenderSize size = render_size(s, options);
    const std::size_t bytes = framebuffer_bytes(size.width, size.height);
    if (bytes * 2 * total > options.max_memory)
      throw InputError("", "a sweep of " + std::to_string(total) + " cells of " + std::to_string(size.width) + "x" +
                               std::to_string(size.height) + " needs more memory than the limit (--max-memory)");
  }

  // Many cells: one thread each, all cores busy. Few: one at a time, each on every core.
  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool across = static_cast<int>(total) >= threads;
  RenderOptions cell_options = options;
  if (across) cell_options.threads = 1;
  std::atomic<int> done{0};
  std::mutex report;
  auto render_cell = [&](std::size_t cell) {
    out.cells[cell].image = render(scenes[cell], cell_options);
    const int n = ++done;
    if (progress) {
      std::lock_guard lock(report);
      progress(n, static_cast<int>(total));
    }
  };
  if (across) {
    Arena arena(threads);
    arena.execute([&] { parallel_each(0, total, render_cell); });
  } else {
    for (std::size_t cell = 0; cell < total; ++cell) render_cell(cell);
  }

  // The sheet: values of the first Vary over the columns, the rest down the rows.
  out.sheet.columns = out.columns;
  if (!varies.empty()) {
    out.sheet.title = "sweep: " + all_paths(varies[0]) + " across";
    for (std::size_t k = 1; k < varies.size(); ++k) out.sheet.title += (k == 1 ? ", " : " x ") + all_paths(varies[k]);
    if (varies.size() > 1) out.sheet.title += " down";
    for (std::size_t i = 0; i < varies[0].values.size(); ++i) out.sheet.column_labels.push_back(assignment(varies[0], i));
    for (int r = 0; r < out.rows && varies.size() > 1; ++r) {
      std::string label;
      const std::vector<std::size_t>& choice = choices[static_cast<std::size_t>(r) * out.columns];
      for (std::size_t k = 1; k < varies.size(); ++k) label += (label.empty() ? "" : ", ") + assignment(varies[k], choice[k]);
      out.sheet.row_labels.push_back(label);
    }
  }
  for (const SweepCell& c : out.cells) out.sheet.cells.push_back({c.image, ""});
  return out;
}

Comparison compare(const Scene& scene, CompareBy by, const RenderOptions& options, int amplify) {
  Comparison out;
  Renderer renderer;
  if (by == CompareBy::model) {
    for (IlluminationModel m : {IlluminationModel::blinn_phong, IlluminationModel::phong}) {
      RenderOptions o = options;
      o.model = m;
      out.names.emplace_back(to_string(m));
      out.renders.push_back(renderer.render(scene, o));
    }
  } else if (by == CompareBy::color) {
    for (ColorMode c : {ColorMode::rgb, ColorMode::spectral}) {
      RenderOptions o = options;
      o.color = c;
      out.names.emplace_back(to_string(c));
      out.renders.push_back(renderer.render(scene, o));
    }
  } else {
    for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong}) {
      RenderOptions o = options;
      o.shading = s;
      out.names.emplace_back(to_string(s));
      out.renders.push_back(renderer.render(scene, o));
    }
  }
  const std::size_t last = out.renders.size() - 1;
  for (std::size_t i = 0; i < last; ++i) {
    Difference d = difference(out.renders[i], out.renders[last], amplify);
    d.label = "|" + out.names[i] + " − " + out.names[last] + "|";
    out.differences.push_back(std::move(d));
  }
  out.sheet.columns = static_cast<int>(out.renders.size());
  out.sheet.title = by == CompareBy::model   ? "illumination model: Blinn-Phong vs Phong"
                    : by == CompareBy::color ? "color: per RGB channel vs per wavelength (CIE 1931)"
                                             : "interpolation: flat vs Gouraud vs Phong";
  for (std::size_t i = 0; i < out.renders.size(); ++i) out.sheet.cells.push_back({out.renders[i], out.names[i]});
  for (const Difference& d : out.differences)
    out.sheet.cells.push_back({d.image, d.label + " ×" + std::to_string(d.amplify) + "\nlargest " +
                                            std::to_string(d.max) + "/255, " + std::to_string(d.pixels) + " px differ"});
  return out;
}

}  // namespace glint
