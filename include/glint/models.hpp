// Model files other tools write: OBJ through glint's own parser, STL, PLY,
// glTF 2.0, 3DS, COLLADA and FBX through Debian's assimp. Each becomes a
// glint::Mesh with a run per material, as an OBJ's usemtl runs are.
#pragma once

#include "glint/error.hpp"
#include "glint/mesh.hpp"
#include "glint/scene.hpp"

#include <filesystem>
#include <span>
#include <string_view>

namespace glint {

struct ModelFormat {
  std::string_view extension;  // ".stl", lower case
  std::string_view name;       // "STL (ASCII or binary)"
  std::string_view mime;       // its freedesktop MIME type, or "" where it has none
};

// Every format load_model reads.
std::span<const ModelFormat> model_formats() noexcept;

// Whether load_model reads the file, by its extension (in any case).
bool is_model_file(const std::filesystem::path& path);

// Loads a model. OBJ as load_obj does; the other formats through assimp:
// triangulated, node transforms applied, points and lines dropped,
// vertices shared where they are identical, a run per material in the file's
// order, each with its material by the rule of docs/scene-format.md (glTF's
// base color, metallic and roughness; the others' diffuse, ambient, specular,
// shininess and emission). Normals are the file's where it gives them per
// vertex (STL's per-face normals are not used), else computed as for an OBJ
// without `vn`. Errors (assimp's among them) are InputErrors naming the file.
// Files over max_bytes / 4 are refused before they are read: assimp holds a
// whole file and its own copy of the scene in memory. Assimp reads in a
// process of its own where the platform has them (posix), with max_bytes
// more memory and `seconds`: a file that crashes or hangs it is an InputError.
Mesh load_model(const std::filesystem::path& path, Warnings* warnings = nullptr, std::size_t max_bytes = SIZE_MAX,
                const NormalOptions& normals = {}, double seconds = 30.0);

// A MeshCache whose scenes' meshes may be in any format load_model reads.
MeshCache model_mesh_cache();

// The same from bytes in memory (the fuzz target), `extension` naming one of
// the formats assimp reads (not ".obj"), read within `seconds`; the reader's
// warnings go to `warnings`.
Mesh load_model_from_memory(std::string_view bytes, std::string_view extension, const std::string& name,
                            std::size_t max_bytes = SIZE_MAX, const NormalOptions& normals = {}, double seconds = 30.0,
                            Warnings* warnings = nullptr);

}  // namespace glint
