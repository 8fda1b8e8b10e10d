// Model files: OBJ on glint's own parser; STL, PLY, glTF 2.0, 3DS, COLLADA
// and FBX through assimp (Debian's libassimp, in glint-assimp.so: assimp.hpp),
// read in an isolated reader process.
#include "glint/models.hpp"
#include "glint/version.hpp"

#include "models/assimp.hpp"
#include "models/reply.hpp"
#include "platform/platform.hpp"

#if GLINT_ASSIMP_MODULE
#include <dlfcn.h>
#endif

#include <array>
#include <cctype>
#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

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

}  // namespace

#if GLINT_ASSIMP
namespace {

#if GLINT_ASSIMP_MODULE
// The module's entry point. The module (and assimp with it) is loaded into
// this process at the first model that needs it, and kept: a glint that
// reads no such model never maps assimp, and every reader process forked
// after the first finds it there. Where it is looked for: $GLINT_ASSIMP_MODULE when set; else where it is installed
// relative to the directory of the program or library holding this code
// (an installed glint's bin/, or its Python package, wherever the prefix
// was moved), where it was installed, and the build tree.
detail::AssimpRead assimp_reader(const std::string& name) {
  std::vector<std::string> candidates;
  if (const char* set = std::getenv("GLINT_ASSIMP_MODULE"); set && *set) {
    candidates.push_back(set);
  } else {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<const void*>(&assimp_reader), &info) != 0 && info.dli_fname) {
      // Where the file is, not a link to it.
      std::error_code ec;
      std::filesystem::path file = std::filesystem::weakly_canonical(info.dli_fname, ec);
      if (ec) file = info.dli_fname;
      const std::filesystem::path here = file.parent_path();
      candidates.push_back((here / GLINT_ASSIMP_FROM_BIN).lexically_normal().string());
#ifdef GLINT_ASSIMP_FROM_PYTHON
      candidates.push_back((here / GLINT_ASSIMP_FROM_PYTHON).lexically_normal().string());
#endif
    }
    candidates.push_back(GLINT_ASSIMP_INSTALLED);
    candidates.push_back(GLINT_ASSIMP_BUILT);
  }
  // Why it did not load: from a file that is there, where one is.
  std::string why;
  bool why_of_a_file = false;
  for (const std::string& path : candidates) {
    void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      const char* error = ::dlerror();
      std::error_code ec;
      const bool there = std::filesystem::exists(path, ec);
      if (why.empty() || (there && !why_of_a_file)) why = error ? error : path, why_of_a_file = there;
      continue;
    }
    if (void* entry = ::dlsym(module, detail::assimp_entry)) return reinterpret_cast<detail::AssimpRead>(entry);
    throw InputError(name, path + " is not glint's assimp module (no " + detail::assimp_entry + ")");
  }
  throw InputError(name, "cannot read this format: glint's assimp module did not load (" + why +
                             "; GLINT_ASSIMP_MODULE names where it is)");
}
#else
detail::AssimpRead assimp_reader(const std::string&) { return &glint_assimp_read; }
#endif

// The mesh assimp reads from the file `name`, or from the bytes `data` where
// `from_memory`, in a process of its own: assimp is someone else's parser of many
// formats and hangs on some damaged files (fuzz_model found a PLY header that
// does), so it runs under the memory cap and a time limit
// (platform::run_isolated). The warnings its reading gave go to `warnings`.
Mesh import_isolated(const std::string& name, const std::string& ext, std::string_view data, bool from_memory,
                     std::size_t max_bytes, const NormalOptions& normals, double seconds, Warnings* warnings) {
  const detail::AssimpRead reader = assimp_reader(name);
  const auto work = [&] {
    const detail::AssimpRequest request{.version = version(),
                                        .name = name.c_str(),
                                        .extension = ext.c_str(),
                                        .data = from_memory ? (data.empty() ? "" : data.data()) : nullptr,
                                        .size = data.size(),
                                        .max_bytes = max_bytes,
                                        .normals = normals};
    std::string out;
    if (reader(request, out) != 0) throw InputError(name, out);
    return out;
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
  return import_isolated(file, ext, {}, false, max_bytes, normals, seconds, warnings);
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
  return import_isolated(name, ext, bytes, true, max_bytes, normals, seconds, warnings);
#endif
}

}  // namespace glint
