// Models through assimp, in a shared module of their own (glint-assimp.so,
// built from assimp.cpp) loaded at the first model that needs it: a glint
// that reads no STL, PLY, glTF, 3DS, COLLADA or FBX model never maps assimp
// (some 3 MB of its pages in every process, and 2-3 ms of each start). The
// reading itself stays in the isolated reader process.
// Where modules cannot be loaded (the portable platform layer) the same code
// is linked in and called directly.
#pragma once

#include "glint/mesh.hpp"

#include <cstddef>
#include <string>

namespace glint::detail {

// What the reader is asked: the model file `name`, or (data not null) the
// `size` bytes `data` named `name`; `extension` (".stl", ...) gives the format.
struct AssimpRequest {
  const char* version;  // glint::version() of the caller: a module of another glint refuses
  const char* name;
  const char* extension;
  const char* data;
  std::size_t size;
  std::size_t max_bytes;
  NormalOptions normals;
};

// The reader's one entry point (in the module, the symbol assimp_entry): 0
// with the mesh and its reading's warnings as write_model_reply's bytes in
// `out`, or 1 with what is wrong in `out` (a message about the model).
using AssimpRead = int (*)(const AssimpRequest& request, std::string& out);
inline constexpr char assimp_entry[] = "glint_assimp_read";

}  // namespace glint::detail

extern "C" int glint_assimp_read(const glint::detail::AssimpRequest& request, std::string& out);
