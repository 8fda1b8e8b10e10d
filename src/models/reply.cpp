// A mesh as bytes and back: how a mesh read in an isolated process (assimp's
// reader, glint-assimp) comes home.
#include "models/reply.hpp"

#include "glint/texture.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint {

namespace {

class Bytes {
 public:
  template <class T>
  void put(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_all(const std::vector<T>& v) {
    put(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) { put_all(std::vector<char>(s.begin(), s.end())); }
  // The textures of the materials to come, each once, all their levels.
  void put_textures(const Mesh& mesh) {
    std::vector<const Texture*> all;
    const auto note = [&](const std::optional<Material>& m) {
      if (m && m->texture && std::find(all.begin(), all.end(), m->texture.get()) == all.end())
        all.push_back(m->texture.get());
    };
    note(mesh.material);
    for (const MeshRun& run : mesh.runs) note(run.material);
    put(all.size());
    for (const Texture* t : all) {
      texture_index[t] = static_cast<std::int64_t>(texture_index.size());
      put_string(t->name);
      put(t->levels.size());
      for (const Texture::Level& l : t->levels) put(l.width), put(l.height), put_all(l.rgb);
    }
  }
  void put_material(const std::optional<Material>& m) {
    put(std::uint8_t{m.has_value()});
    if (!m) return;
    for (const Color& c : {m->emission, m->ambient, m->diffuse, m->specular}) put(c), put(m->shininess);
    put(m->texture ? texture_index.at(m->texture.get()) : std::int64_t{-1});
  }
  std::string out;
  std::map<const Texture*, std::int64_t> texture_index;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  template <class T>
  std::vector<T> get_all() {
    const auto n = get<std::size_t>();
    if (n > in_.size() / sizeof(T)) throw InputError("", "a damaged mesh from the reader");
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }
  std::string get_string() {
    const std::vector<char> s = get_all<char>();
    return {s.begin(), s.end()};
  }
  void get_textures() {
    const auto n = get<std::size_t>();
    for (std::size_t i = 0; i < n && i <= in_.size(); ++i) {
      Texture t;
      t.name = get_string();
      const auto levels = get<std::size_t>();
      for (std::size_t l = 0; l < levels && l <= in_.size(); ++l) {
        Texture::Level level;
        level.width = get<int>(), level.height = get<int>();
        level.rgb = get_all<std::uint8_t>();
        t.levels.push_back(std::move(level));
      }
      if (!valid_texture(t)) throw InputError("", "a damaged texture from the reader");
      textures_.push_back(std::make_shared<const Texture>(std::move(t)));
    }
  }
  // A flag, one byte: 0 or 1 (any other byte is no bool).
  bool get_flag() {
    const auto b = get<std::uint8_t>();
    if (b > 1) throw InputError("", "a damaged mesh from the reader");
    return b == 1;
  }
  std::optional<Material> get_material() {
    if (!get_flag()) return std::nullopt;
    Material m;
    for (Color* c : {&m.emission, &m.ambient, &m.diffuse, &m.specular}) *c = get<Color>(), m.shininess = get<float>();
    const auto texture = get<std::int64_t>();
    if (texture >= 0 && static_cast<std::size_t>(texture) < textures_.size())
      m.texture = textures_[static_cast<std::size_t>(texture)];
    else if (texture != -1)
      throw InputError("", "a damaged mesh from the reader");
    return m;
  }

 private:
  void take(void* to, std::size_t n) {
    if (n > in_.size()) throw InputError("", "a damaged mesh from the reader");
    if (n == 0) return;  // `to` may be null (an empty array)
    std::memcpy(to, in_.data(), n);
    in_.remove_prefix(n);
  }
  std::string_view in_;
  std::vector<std::shared_ptr<const Texture>> textures_;
};

}  // namespace

// The mesh, with the warnings its reading gave.
std::string detail::write_model_reply(const Mesh& mesh, const Warnings& warnings) {
  Bytes b;
  b.put(warnings.size());
  for (const std::string& w : warnings) b.put_string(w);
  b.put_all(mesh.positions), b.put_all(mesh.normals), b.put_all(mesh.colors), b.put_all(mesh.texcoords);
  b.put_all(mesh.indices);
  b.put_textures(mesh);
  b.put_material(mesh.material);
  b.put(mesh.runs.size());
  for (const MeshRun& run : mesh.runs) {
    b.put(run.first_triangle), b.put(run.first_vertex);
    b.put_string(run.name);
    b.put_material(run.material);
  }
  return std::move(b.out);
}

Mesh detail::read_model_reply(std::string_view bytes, Warnings* warnings) {
  Reader r(bytes);
  const auto notes = r.get<std::size_t>();
  for (std::size_t i = 0; i < notes && i < bytes.size(); ++i) {
    std::string w = r.get_string();
    if (warnings) warnings->push_back(std::move(w));
  }
  Mesh mesh;
  mesh.positions = r.get_all<Vec3>(), mesh.normals = r.get_all<Vec3>(), mesh.colors = r.get_all<Vec3>();
  mesh.texcoords = r.get_all<Vec2>(), mesh.indices = r.get_all<std::uint32_t>();
  r.get_textures();
  mesh.material = r.get_material();
  const auto runs = r.get<std::size_t>();
  for (std::size_t i = 0; i < runs && i < bytes.size(); ++i) {
    MeshRun run;
    run.first_triangle = r.get<std::size_t>(), run.first_vertex = r.get<std::size_t>();
    run.name = r.get_string();
    run.material = r.get_material();
    mesh.runs.push_back(std::move(run));
  }
  // What every mesh glint makes holds, and the renderer relies on.
  const auto damaged = [] { throw InputError("", "a damaged mesh from the reader"); };
  const std::size_t n = mesh.positions.size();
  if (mesh.normals.size() != n || (!mesh.colors.empty() && mesh.colors.size() != n) ||
      (!mesh.texcoords.empty() && mesh.texcoords.size() != n) || mesh.indices.size() % 3 != 0)
    damaged();
  for (const std::uint32_t i : mesh.indices)
    if (i >= n) damaged();
  if (mesh.runs.size() == 1 ||
      (!mesh.runs.empty() && (mesh.runs[0].first_triangle != 0 || mesh.runs[0].first_vertex != 0)))
    damaged();
  for (std::size_t k = 1; k < mesh.runs.size(); ++k)
    if (mesh.runs[k].first_triangle <= mesh.runs[k - 1].first_triangle ||
        mesh.runs[k].first_triangle >= mesh.triangle_count() ||
        mesh.runs[k].first_vertex < mesh.runs[k - 1].first_vertex || mesh.runs[k].first_vertex > n)
      damaged();
  return mesh;
}
}  // namespace glint
