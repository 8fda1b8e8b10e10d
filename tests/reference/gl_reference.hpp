// The reference renderer: a glint scene drawn by Mesa (llvmpipe through OSMesa,
// a GL 2.1 compatibility context). Blinn-Phong-family gouraud scenes with at
// most 8 lights use real glLight/glMaterial; the rest use GLSL 1.20 shaders
// that evaluate the same equation per vertex or per fragment.
#pragma once

#include "glint/render.hpp"

#include <string>

namespace glint::reference {

// How the reference drew a scene.
enum class GlPath { fixed_function, glsl_per_vertex, glsl_per_fragment, glsl_flat };
std::string to_string(GlPath path);

// Draws `scene` with Mesa and reads the pixels back (first row at the top).
// Throws std::runtime_error when OSMesa or a shader fails.
Image render_gl(const Scene& scene, const RenderOptions& options = {}, GlPath* path = nullptr);

// The same, drawn once more `frames` times in the same context after that
// warm-up; the mean time of those frames (draw + glFinish) goes to ms_per_frame.
// Meshes are uploaded once to buffer objects (GL_STATIC_DRAW) before the
// first frame and drawn from them with glDrawElements, as an application
// keeps them: the timed frames are llvmpipe at its best, not re-sending
// client-side arrays.
// MeshStorage::client_arrays instead re-sends the meshes from client memory
// every frame (glVertexPointer on the mesh's own arrays): the old harness,
// kept as a second figure.
enum class MeshStorage { buffer_objects, client_arrays };
Image render_gl_timed(const Scene& scene, const RenderOptions& options, int frames, double* ms_per_frame,
                      GlPath* path = nullptr, MeshStorage storage = MeshStorage::buffer_objects);

}  // namespace glint::reference
