// Model files through assimp (Debian's libassimp): STL, PLY, glTF 2.0, 3DS,
// COLLADA, FBX to a glint::Mesh with a run per material. Built as the module
// glint-assimp.so (see assimp.hpp), or into glint_models where modules are
// not loaded.
#include "models/assimp.hpp"

#include "glint/error.hpp"
#include "glint/texture.hpp"
#include "glint/version.hpp"
#include "models/reply.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/texture.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <new>
#include <string>

namespace glint {

namespace {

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
  bool any_colors = false;     // vertex colors (set 0); white in meshes without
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
}  // namespace

}  // namespace glint

extern "C" __attribute__((visibility("default"))) int glint_assimp_read(const glint::detail::AssimpRequest& request,
                                                                        std::string& out) {
  using namespace glint;
  try {
    if (std::strcmp(request.version, version()) != 0) {
      out = std::string("glint-assimp.so is of glint ") + version() + ", this glint is " + request.version +
            ": install them together";
      return 1;
    }
    const std::string name = request.name, ext = request.extension;
    Assimp::Importer importer;
    Warnings notes;
    const auto read = [&](unsigned flags) {
      return request.data ? importer.ReadFileFromMemory(request.data, request.size, flags, ext.c_str() + 1)
                          : importer.ReadFile(name, flags);
    };
    out =
        detail::write_model_reply(import(importer, name, ext, read, request.max_bytes, request.normals, notes), notes);
    return 0;
  } catch (const std::bad_alloc&) {
    out = "out of memory reading it (--max-memory)";
  } catch (const std::exception& e) {  // InputError among them: its file is the request's name
    out = e.what();
  }
  return 1;
}
