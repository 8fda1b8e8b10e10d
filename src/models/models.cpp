// Model files through assimp (Debian's libassimp): STL, PLY, glTF 2.0, 3DS,
// COLLADA, FBX to a glint::Mesh with a run per material. OBJ stays on
// glint's own parser.
#include "glint/models.hpp"
#include "glint/texture.hpp"

#include "models/reply.hpp"
#include "platform/platform.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/texture.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <system_error>

namespace glint {

namespace {

constexpr std::array<ModelFormat, 8> formats{{
    {".obj", "Wavefront OBJ (glint's own parser)", "model/obj"},
    {".stl", "STL (ASCII or binary)", "model/stl"},
    {".ply", "PLY (ASCII or binary)", ""},
    {".gltf", "glTF 2.0 (JSON)", "model/gltf+json"},
    {".glb", "glTF 2.0 (binary)", "model/gltf-binary"},
    {".3ds", "3D Studio", "image/x-3ds"},
    {".dae", "COLLADA", "model/vnd.collada+xml"},
    {".fbx", "FBX", ""},
}};

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

#if GLINT_ASSIMP
Color color_of(const aiMaterial& m, const char* key, unsigned type, unsigned index, Color fallback) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
  return {c.r, c.g, c.b, 1.0f};
}

float float_of(const aiMaterial& m, const char* key, unsigned type, unsigned index, float fallback) {
  float v = 0;
  return m.Get(key, type, index, v) == AI_SUCCESS && std::isfinite(v) ? v : fallback;
}

Color finite(Color c) {
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(c[k])) c[k] = 0.0f;
  return c;
}

// The Blinn-Phong material of one of the file's: glTF's metallic-roughness
// (base color to k_d and k_a, metallic between a dielectric's 4% and the base
// color for k_s, roughness to n_s = 2 / alpha^2 - 2 with alpha = roughness^2,
// emissive to k_e), or the classic colors the other formats carry. Assimp's
// default material (a file without materials: always for STL and PLY, whose
// formats have none; glTF's default material, white, metallic 1, roughness
// 1, no emission) is none: the model is framed with glint's plastic, as an
// OBJ without MTL is.
std::optional<Material> material_of(const aiMaterial& m, const std::string& extension) {
  if (extension == ".stl" || extension == ".ply") return std::nullopt;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME)
    return std::nullopt;
  Material mat;
  aiColor4D base;
  const bool pbr = m.Get(AI_MATKEY_BASE_COLOR, base) == AI_SUCCESS;
  const float opacity = std::clamp(float_of(m, AI_MATKEY_OPACITY, 1.0f), 0.0f, 1.0f);
  if (pbr) {
    const float metallic = std::clamp(float_of(m, AI_MATKEY_METALLIC_FACTOR, 1.0f), 0.0f, 1.0f);
    const float roughness = std::clamp(float_of(m, AI_MATKEY_ROUGHNESS_FACTOR, 1.0f), 0.0f, 1.0f);
    const Color glow = color_of(m, AI_MATKEY_COLOR_EMISSIVE, Color(0.0f));
    if (base.r == 1 && base.g == 1 && base.b == 1 && base.a == 1 && metallic == 1 && roughness == 1 && glow.r == 0 &&
        glow.g == 0 && glow.b == 0)
      return std::nullopt;
    const Color b = finite({base.r, base.g, base.b, 1.0f});
    mat.diffuse = b * (1.0f - metallic);
    mat.ambient = mat.diffuse;
    mat.specular = Color(0.04f * (1.0f - metallic)) + b * metallic;
    const float alpha = std::max(roughness * roughness, 0.03f);
    mat.shininess = std::min(2.0f / (alpha * alpha) - 2.0f, 1000.0f);
    mat.diffuse.a = std::isfinite(base.a) ? std::clamp(base.a, 0.0f, 1.0f) : 1.0f;
  } else {
    mat.diffuse = finite(color_of(m, AI_MATKEY_COLOR_DIFFUSE, mat.diffuse));
    mat.ambient = finite(color_of(m, AI_MATKEY_COLOR_AMBIENT, mat.diffuse * 0.2f / 0.8f));
    const float strength = float_of(m, AI_MATKEY_SHININESS_STRENGTH, 1.0f);
    mat.specular = finite(color_of(m, AI_MATKEY_COLOR_SPECULAR, mat.specular) * strength);
    mat.shininess = std::clamp(float_of(m, AI_MATKEY_SHININESS, 0.0f), 0.0f, 1000.0f);
    mat.diffuse.a = opacity;
  }
  mat.emission = finite(color_of(m, AI_MATKEY_COLOR_EMISSIVE, mat.emission));
  for (Color* c : {&mat.emission, &mat.ambient, &mat.specular}) c->a = 1.0f;
  return mat;
}

// A material's diffuse (glTF: base color) texture: embedded in the file (a
// PNG or JPEG, or assimp's own texels) or a file beside it; each read once.
// One that is not there is a warning (drawn untextured), one that is no
// readable image an error naming it.
class ModelTextures {
 public:
  ModelTextures(const aiScene& scene, const std::string& file, std::size_t max_pixels, Warnings& warnings)
      : scene_(scene), file_(file), max_pixels_(max_pixels), warnings_(warnings) {}

  std::shared_ptr<const Texture> of(const aiMaterial& m) {
    aiString path;
    if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &path) != AI_SUCCESS &&
        m.GetTexture(aiTextureType_DIFFUSE, 0, &path) != AI_SUCCESS)
      return nullptr;
    const std::string name = path.C_Str();
    const auto [it, inserted] = loaded_.try_emplace(name);
    if (inserted) it->second = load(name);
    return it->second;
  }

 private:
  std::shared_ptr<const Texture> load(const std::string& name) {
    if (const aiTexture* t = scene_.GetEmbeddedTexture(name.c_str())) {
      const std::string what = file_ + " (texture " + name + ")";
      if (t->mHeight == 0)  // a compressed image of mWidth bytes
        return std::make_shared<const Texture>(make_texture(
            decode_image({reinterpret_cast<const std::uint8_t*>(t->pcData), t->mWidth}, what, max_pixels_), what));
      if (t->mWidth > unsigned(max_texture_size) || t->mHeight > unsigned(max_texture_size) ||
          std::size_t{t->mWidth} * t->mHeight > max_pixels_)
        throw InputError(file_, "texture " + name + " is over the limits");
      Image image;
      image.width = static_cast<int>(t->mWidth), image.height = static_cast<int>(t->mHeight);
      image.rgb.resize(std::size_t{t->mWidth} * t->mHeight * 3);
      for (std::size_t i = 0; i < std::size_t{t->mWidth} * t->mHeight; ++i)
        image.rgb[3 * i] = t->pcData[i].r, image.rgb[3 * i + 1] = t->pcData[i].g, image.rgb[3 * i + 2] = t->pcData[i].b;
      return std::make_shared<const Texture>(make_texture(image, what));
    }
    const std::filesystem::path dir = std::filesystem::path(file_).parent_path();
    std::filesystem::path path = dir / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {  // written on Windows: backslashes
      std::string slashes = name;
      std::replace(slashes.begin(), slashes.end(), '\\', '/');
      path = dir / slashes;
    }
    if (!std::filesystem::is_regular_file(path, ec)) {
      warnings_.push_back(file_ + ": texture '" + name + "' not found; drawn without it");
      return nullptr;
    }
    return load_texture(path, max_pixels_);
  }

  const aiScene& scene_;
  const std::string& file_;
  std::size_t max_pixels_;
  Warnings& warnings_;
  std::map<std::string, std::shared_ptr<const Texture>> loaded_;
};

Mesh mesh_of(const aiScene& scene, const std::string& file, const std::string& extension, std::size_t max_bytes,
             const NormalOptions& normal_options, Warnings& warnings) {
  // Textures take at most the memory limit, 4 bytes a texel with the mipmaps.
  ModelTextures textures(scene, file, max_bytes / 4, warnings);
  const bool use_normals = extension != ".stl";
  Mesh mesh;
  std::vector<MeshRun> runs;
  bool all_normals = use_normals;
  bool any_colors = false;  // vertex colors (set 0); white in meshes without
  bool any_texcoords = false;  // texture coordinates (set 0); (0, 0) in meshes without
  std::size_t vertices = 0, triangles = 0;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[i];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    vertices += m.mNumVertices, triangles += m.mNumFaces;
    all_normals = all_normals && m.HasNormals();
    any_colors = any_colors || m.HasVertexColors(0);
    any_texcoords = any_texcoords || m.HasTextureCoords(0);
  }
  if (triangles == 0) throw InputError(file, "nothing to draw: the file has no triangles");
  if (vertices * (24 + (any_colors ? 12 : 0) + (any_texcoords ? 8 : 0)) + triangles * 12 > max_bytes)
    throw InputError(file, "the mesh needs more than the memory limit of " + std::to_string(max_bytes >> 20) +
                               " MiB (--max-memory)");
  mesh.positions.reserve(vertices);
  mesh.indices.reserve(3 * triangles);
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[i];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || m.mNumFaces == 0) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    MeshRun run;
    run.first_triangle = mesh.indices.size() / 3;
    if (m.mMaterialIndex < scene.mNumMaterials) {
      const aiMaterial& material = *scene.mMaterials[m.mMaterialIndex];
      aiString name;
      if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) run.name = name.C_Str();
      run.material = material_of(material, extension);
      if (std::shared_ptr<const Texture> texture = textures.of(material)) {
        if (!run.material) run.material = Material{};
        run.material->texture = std::move(texture);
      }
    }
    if (runs.empty() || runs.back().name != run.name || runs.back().material.has_value() != run.material.has_value() ||
        (run.material && runs.back().material->texture != run.material->texture))
      runs.push_back(std::move(run));
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D& p = m.mVertices[v];
      mesh.positions.emplace_back(p.x, p.y, p.z);
      if (all_normals) mesh.normals.emplace_back(m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z);
      if (any_colors)
        mesh.colors.push_back(m.HasVertexColors(0) ? Vec3(m.mColors[0][v].r, m.mColors[0][v].g, m.mColors[0][v].b)
                                                   : Vec3(1.0f));
      if (any_texcoords)
        mesh.texcoords.push_back(m.HasTextureCoords(0) ? Vec2(m.mTextureCoords[0][v].x, m.mTextureCoords[0][v].y)
                                                       : Vec2(0.0f));
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;
      bool inside = true;
      for (unsigned k = 0; k < 3; ++k) inside = inside && face.mIndices[k] < m.mNumVertices;
      if (!inside) throw InputError(file, "a face refers to a vertex the mesh does not have");
      for (unsigned k = 0; k < 3; ++k) mesh.indices.push_back(base + face.mIndices[k]);
    }
  }
  if (all_normals) {
    for (Vec3& n : mesh.normals) {
      const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      n = len > 0.0f && std::isfinite(len) ? n / len : Vec3(0.0f, 0.0f, 1.0f);
    }
  } else {
    const NormalOptions defaults;
    if (!normal_options.faceted && normal_options.weighting == defaults.weighting &&
        normal_options.crease_angle >= 180.0f)
      compute_smooth_normals(mesh);
    else
      compute_normals(mesh, normal_options);
    for (Vec3& n : mesh.normals) {
      const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      n = len > 0.0f ? n / len : Vec3(0.0f, 0.0f, 1.0f);
    }
  }
  // Runs whose faces were none of them triangles are dropped (each run draws something).
  const std::size_t total = mesh.triangle_count();
  std::vector<MeshRun> drawn;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (runs[r].first_triangle < (r + 1 < runs.size() ? runs[r + 1].first_triangle : total))
      drawn.push_back(std::move(runs[r]));
  if (!drawn.empty()) mesh.material = drawn.front().material;
  set_runs(mesh, std::move(drawn));
  return mesh;
}

// Assimp's reading: triangles only, node transforms applied, identical
// vertices shared; STL's per-face normals dropped before vertices are joined
// (so that a face's corners meet its neighbours', as in an OBJ of the same
// geometry).
Mesh import(Assimp::Importer& importer, const std::string& file, const std::string& extension,
            const std::function<const aiScene*(unsigned)>& read, std::size_t max_bytes, const NormalOptions& normals,
            Warnings& warnings) {
  const bool stl = extension == ".stl";
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Vertex colors are kept (PLY, glTF, COLLADA, FBX carry them), but not STL's
  // per-face colors of one exporter's dialect; texture coordinates (set 0) too.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                  aiComponent_LIGHTS | aiComponent_CAMERAS |
                                  (stl ? int{aiComponent_NORMALS} | int{aiComponent_COLORS} : 0));
  const unsigned flags = aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_SortByPType |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices;
  const aiScene* scene = read(flags);
  if (!scene) {
    std::string why = importer.GetErrorString();
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError(file, why.empty() ? "cannot read the model" : "cannot read the model: " + why);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw InputError(file, "the model is incomplete (no meshes)");
  return mesh_of(*scene, file, extension, max_bytes, normals, warnings);
}

#endif

// A mesh as bytes and back: how a mesh read in an isolated process comes home.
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

namespace {

// Assimp is someone else's parser of many formats and hangs on some damaged
// files (fuzz_model found a PLY header that does): each file is read in a
// process of its own (platform::run_isolated), with the memory cap and a time
// limit.
}  // namespace

#if GLINT_ASSIMP
namespace {

// The mesh assimp reads (read(importer, flags) runs the importer) in a
// process of its own; the warnings its reading gave go to `warnings`.
template <class Read>
Mesh import_isolated(const std::string& name, const std::string& ext, Read read, std::size_t max_bytes,
                     const NormalOptions& normals, double seconds, Warnings* warnings) {
  const auto work = [&] {
    Assimp::Importer importer;
    Warnings notes;
    const Mesh mesh = import(
        importer, name, ext, [&](unsigned flags) { return read(importer, flags); }, max_bytes, normals, notes);
    return detail::write_model_reply(mesh, notes);
  };
  return detail::read_model_reply(platform::run_isolated(work, seconds, max_bytes, name), warnings);
}

}  // namespace
#endif

std::span<const ModelFormat> model_formats() noexcept { return formats; }

MeshCache model_mesh_cache() {
  MeshCache cache;
  cache.load = [](const std::filesystem::path& path, Warnings* w, std::size_t bytes, const NormalOptions& normals) {
    return std::make_shared<const Mesh>(load_model(path, w, bytes, normals));
  };
  return cache;
}

bool is_model_file(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  for (const ModelFormat& f : model_formats())
    if (f.extension == ext) return true;
  return false;
}

Mesh load_model(const std::filesystem::path& path, Warnings* warnings, std::size_t max_bytes,
                const NormalOptions& normals, double seconds) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return load_obj(path, warnings, max_bytes, normals);
  const std::string file = path.string();
  if (!is_model_file(path)) throw InputError(file, "not a model glint reads (by its extension)");
#if !GLINT_ASSIMP
  (void)seconds;
  throw InputError(file, "this glint was built without assimp (-DGLINT_MODELS=OFF): it reads OBJ models only");
#else
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(file, "cannot open the model");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(file, "cannot read the model");
  if (size > max_bytes / 4)
    throw InputError(file, "the model file is over a quarter of the memory limit of " +
                               std::to_string(max_bytes >> 20) + " MiB (--max-memory)");
  return import_isolated(
      file, ext, [&](Assimp::Importer& importer, unsigned flags) { return importer.ReadFile(file, flags); }, max_bytes,
      normals, seconds, warnings);
#endif
}

Mesh load_model_from_memory(std::string_view bytes, std::string_view extension, const std::string& name,
                            std::size_t max_bytes, const NormalOptions& normals, double seconds, Warnings* warnings) {
  const std::string ext(extension);
  if (bytes.size() > max_bytes / 4) throw InputError(name, "the model is over a quarter of the memory limit");
#if !GLINT_ASSIMP
  (void)normals, (void)seconds, (void)ext, (void)warnings;
  throw InputError(name, "this glint was built without assimp (-DGLINT_MODELS=OFF): it reads OBJ models only");
#else
  return import_isolated(
      name, ext,
      [&](Assimp::Importer& importer, unsigned flags) {
        return importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, ext.c_str() + 1);
      },
      max_bytes, normals, seconds, warnings);
#endif
}

}  // namespace glint
