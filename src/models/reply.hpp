// What the isolated model reader sends home: a mesh (its textures and
// materials with it) and the warnings its reading gave, as bytes. The parent
// reads them as hostile input: a reader process that a model file took over
// may send anything.
#pragma once

#include "glint/error.hpp"
#include "glint/mesh.hpp"

#include <string>
#include <string_view>

namespace glint::detail {

std::string write_model_reply(const Mesh& mesh, const Warnings& warnings);

// The mesh write_model_reply wrote, its warnings appended to `warnings` (or
// dropped); InputError "a damaged mesh from the reader" for bytes that are
// not such a mesh, or a mesh that breaks what meshes hold (a normal for each
// position, indices inside, runs in order).
Mesh read_model_reply(std::string_view bytes, Warnings* warnings);

}  // namespace glint::detail
