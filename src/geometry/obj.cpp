// OBJ/MTL loading through tinyobjloader's ObjReader, after a line-by-line check
// that names the line of anything tinyobjloader would silently accept.
#include "glint/mesh.hpp"

#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <glm/geometric.hpp>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace glint {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "cannot read file");
  return std::move(s).str();
}

bool parse_number(std::string_view token, double& value) {
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

bool parse_index(std::string_view token, long& value) {
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// Checks the statements that carry numbers; the rest is left to tinyobjloader.
void check_obj_text(const std::string& text, const std::string& file) {
  long counts[3] = {0, 0, 0};  // v, vt, vn defined so far
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string_view line(text.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    std::vector<std::pair<std::string_view, int>> tokens;  // token, 1-based column
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
      if (i > start) tokens.emplace_back(line.substr(start, i - start), static_cast<int>(start) + 1);
    }
    if (tokens.empty()) continue;
    const std::string_view kind = tokens[0].first;
    auto fail = [&](int col, const std::string& what) {
      throw InputError(file, what, line_no, col);
    };
    if (kind == "v" || kind == "vn" || kind == "vt") {
      const std::size_t min = kind == "vt" ? 1 : 3;
      if (tokens.size() - 1 < min)
        fail(tokens[0].second, "'" + std::string(kind) + "' needs " + std::to_string(min) +
                                   " numbers, found " + std::to_string(tokens.size() - 1));
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        double value;
        if (!parse_number(tokens[k].first, value))
          fail(tokens[k].second, "'" + std::string(tokens[k].first) + "' is not a number");
        if (!std::isfinite(value))
          fail(tokens[k].second, "'" + std::string(tokens[k].first) + "' is not a finite number");
      }
      ++counts[kind == "v" ? 0 : kind == "vt" ? 1 : 2];
    } else if (kind == "f") {
      if (tokens.size() < 4)
        fail(tokens[0].second, "a face needs at least 3 vertices, found " +
                                   std::to_string(tokens.size() - 1));
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::string_view ref = tokens[k].first;
        std::size_t part_start = 0;
        for (int part = 0; part < 3 && part_start <= ref.size(); ++part) {
          std::size_t slash = ref.find('/', part_start);
          if (slash == std::string_view::npos) slash = ref.size();
          const std::string_view idx = ref.substr(part_start, slash - part_start);
          part_start = slash + 1;
          if (idx.empty()) {
            if (part == 0) fail(tokens[k].second, "face vertex '" + std::string(ref) + "' has no position index");
            continue;
          }
          long value;
          if (!parse_index(idx, value))
            fail(tokens[k].second, "'" + std::string(ref) + "' is not a face vertex (v, v/vt, v//vn or v/vt/vn)");
          const char* names[3] = {"vertex", "texture coordinate", "normal"};
          if (value == 0 || value > counts[part] || value < -counts[part])
            fail(tokens[k].second, std::string(names[part]) + " index " + std::to_string(value) +
                                       " is out of range (" + std::to_string(counts[part]) +
                                       " defined so far)");
          if (slash == ref.size()) break;
        }
      }
    }
  }
}

Material material_from_mtl(const tinyobj::material_t& m) {
  Material mat;
  mat.emission = {m.emission[0], m.emission[1], m.emission[2], 1.0f};
  mat.ambient = {m.ambient[0], m.ambient[1], m.ambient[2], 1.0f};
  mat.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
  mat.specular = {m.specular[0], m.specular[1], m.specular[2], 1.0f};
  mat.shininess = std::max(m.shininess, 0.0f);
  return mat;
}

}  // namespace

Mesh load_obj(const std::filesystem::path& path, Warnings* warnings) {
  const std::string file = path.string();
  const std::string text = read_text(path);
  check_obj_text(text, file);

  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = path.parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(file, config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(file, err.empty() ? "cannot parse OBJ file" : err);
  }
  if (warnings && !reader.Warning().empty()) {
    std::istringstream lines(reader.Warning());
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) warnings->push_back(file + ": " + line);
  }

  const auto& attrib = reader.GetAttrib();
  const auto& shapes = reader.GetShapes();
  bool all_normals = true;
  int first_material = -1;
  for (const auto& shape : shapes) {
    for (const auto& idx : shape.mesh.indices) all_normals = all_normals && idx.normal_index >= 0;
    for (int id : shape.mesh.material_ids)
      if (first_material < 0 && id >= 0) first_material = id;
  }

  Mesh mesh;
  if (all_normals) {
    // One glint vertex per distinct (position, normal) pair.
    std::unordered_map<std::uint64_t, std::uint32_t> vertex_of;
    for (const auto& shape : shapes)
      for (const auto& idx : shape.mesh.indices) {
        const std::uint64_t key = (static_cast<std::uint64_t>(idx.vertex_index) << 32) |
                                  static_cast<std::uint32_t>(idx.normal_index);
        auto [it, inserted] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
        if (inserted) {
          const float* p = &attrib.vertices[3 * static_cast<std::size_t>(idx.vertex_index)];
          const float* n = &attrib.normals[3 * static_cast<std::size_t>(idx.normal_index)];
          mesh.positions.emplace_back(p[0], p[1], p[2]);
          const Vec3 normal(n[0], n[1], n[2]);
          const float len = glm::length(normal);
          mesh.normals.push_back(len > 0.0f ? normal / len : Vec3(0.0f, 0.0f, 1.0f));
        }
        mesh.indices.push_back(it->second);
      }
  } else {
    const std::size_t count = attrib.vertices.size() / 3;
    mesh.positions.reserve(count);
    for (std::size_t i = 0; i < count; ++i)
      mesh.positions.emplace_back(attrib.vertices[3 * i], attrib.vertices[3 * i + 1],
                                  attrib.vertices[3 * i + 2]);
    for (const auto& shape : shapes)
      for (const auto& idx : shape.mesh.indices)
        mesh.indices.push_back(static_cast<std::uint32_t>(idx.vertex_index));
    compute_smooth_normals(mesh);
  }
  if (first_material >= 0 && static_cast<std::size_t>(first_material) < reader.GetMaterials().size())
    mesh.material = material_from_mtl(reader.GetMaterials()[static_cast<std::size_t>(first_material)]);
  if (mesh.indices.empty() && warnings) warnings->push_back(file + ": the OBJ file has no faces");
  return mesh;
}

}  // namespace glint
