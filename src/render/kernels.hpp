// The lighting equation as a SIMD kernel over many points at once (Google
// Highway, dispatched at run time to the best target the CPU has). It computes
// exactly what glint::shade defines, and is tested against it.
#pragma once

#include "glint/shading.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint {

// The enabled eye-space lights, with what depends only on the light precomputed.
struct KernelLight {
  bool directional = true;
  bool spot = false;             // a positional light with cutoff < 180
  float x = 0, y = 0, z = 1;     // unit L (directional) or the position (positional)
  float hx = 0, hy = 0, hz = 1;  // directional, non-local viewer: unit H = normalize(L + (0,0,1))
  float ambient[3]{}, diffuse[3]{}, specular[3]{};
  float sx = 0, sy = 0, sz = -1;  // unit spot direction
  float cos_cutoff = -1, exponent = 0;
  float constant = 1, linear = 0, quadratic = 0;
};
using KernelLights = std::vector<KernelLight>;

KernelLights make_kernel_lights(const std::vector<Light>& eye_lights);

// A material's components, rgb.
struct KernelMaterial {
  float emission[3], ambient[3], diffuse[3], specular[3], shininess;
};
KernelMaterial make_kernel_material(const Material& m);

// n points: eye-space positions and normals, structure of arrays.
struct KernelInput {
  const float *px, *py, *pz, *nx, *ny, *nz;
  std::size_t n;
  bool negate = false;     // light -N (back faces with two-sided lighting)
  bool normalize = false;  // renormalize N first (interpolated normals)
  bool clamp = true;       // false: the unclamped sums, specular always apart in the secondary planes
  // Clamped only: also each point's image bytes, round(primary + secondary
  // clamped to [0, 1]) x 255, as r | g << 8 | b << 16; or null.
  std::uint32_t* packed = nullptr;
};

// Writes 6 planes of n floats to `out`: the clamped primary r, g, b, then the
// clamped secondary (separate specular; zero otherwise) r, g, b. Unclamped
// (in.clamp false), the primary is emission + ambient + diffuse and the
// secondary the specular term, whatever the light model's separate_specular.
void shade_points(const KernelLights& lights, const KernelMaterial& material, IlluminationModel model,
                  const LightModel& light_model, const KernelInput& in, float* out);

}  // namespace glint

namespace glint {

// A tile's depth and triangle buffers hold 64 x 64 pixels in 4 x 4 blocks, so
// that a block of pixels is one run of memory.
constexpr int raster_tile_shift = 6;
constexpr int raster_tile_size = 1 << raster_tile_shift;
constexpr int tile_index(int i, int j) noexcept {
  return ((j >> 2) * (raster_tile_size / 4) + (i >> 2)) * 16 + (j & 3) * 4 + (i & 3);
}

// A triangle as setup bins it.
struct BinnedTriangle {
  std::uint32_t v[3];  // vertices, counter-clockwise in window coordinates
  std::uint32_t info;  // source << 1 | front
  // The object (gouraud, phong) or the source triangle (flat).
  std::uint32_t source() const noexcept { return info >> 1; }
  // Counter-clockwise as given (not flipped).
  bool front() const noexcept { return (info & 1u) != 0; }
};

// Colors the rasterizer writes itself, instead of triangle ids (gouraud and
// flat shading): each pixel's RGB bytes in the low 24 bits.
struct RasterColors {
  // Gouraud: `stride` floats a vertex; primary rgb at 0 (front faces) or at
  // `back` (back faces), each followed by the secondary rgb when `secondary`.
  const float* varyings = nullptr;
  int stride = 0, back = 0;
  bool secondary = false;
  // Flat: rgb a source triangle, then the back face's rgb when two-sided.
  const float* faces = nullptr;
  bool two_sided = false;
};

struct RasterInput {
  const BinnedTriangle* triangles;
  const std::int32_t* screen;  // 4 words a vertex, as in SetupInput
  // Indices at or above vertex_count are a chunk's clip-generated vertices:
  // vertex index - vertex_count + clip_base in screen (and the varyings).
  std::uint32_t vertex_count, clip_base;
  int tx0, ty0;                // the tile's first pixel
  int width, height;           // the tile's pixels inside the viewport
  const RasterColors* colors;  // null: write triangle ids
  // Writing ids: the varyings (`stride` floats a vertex) the planes are made
  // from, fetched ahead with the vertices; or null.
  const float* varyings = nullptr;
  int stride = 0;
  // Writing ids: where each triangle that draws gets its planes, 5 + 3 stride
  // floats from planes + id * (5 + 3 stride), laid out as interpolate_tile
  // reads them: vertex 0 in pixel units, then q = 1/w and each varying / w
  // as value, d/di, d/dj over pixel indices relative to vertex 0. Or null.
  float* planes = nullptr;
};

// A tile's buffers, 64 x 64 pixels in tile_index order, each aligned to 64 bytes.
struct RasterTarget {
  std::uint32_t* depth;      // 24-bit depths
  std::uint32_t* ids;        // triangle ids, or colors
  std::uint32_t* block_max;  // the largest depth of each 4 x 4 block
};

// A triangle that drew a pixel: its index in the input, vertex 0 in pixel
// units, and its barycentric planes over pixel indices relative to vertex 0:
// lambda_1 = a1 di + b1 dj, lambda_2 = a2 di + b2 dj.
struct RasterDrawn {
  std::uint32_t index;
  float x0, y0, a1, b1, a2, b2;
};

// A drawing triangle's planes, as RasterInput::planes lays them out, from
// its barycentric slopes, each vertex's 1/w and its `count` varyings: the
// plane through f0, f1, f2 at the vertices is f0 + lambda_1 (f1 - f0) +
// lambda_2 (f2 - f0).
inline void triangle_planes(const RasterDrawn& d, const float oow[3], const float* const varyings[3], int count,
                            float* out) noexcept {
  const auto plane = [&](float f0, float f1, float f2, float* p) {
    p[0] = f0;
    p[1] = d.a1 * (f1 - f0) + d.a2 * (f2 - f0);
    p[2] = d.b1 * (f1 - f0) + d.b2 * (f2 - f0);
  };
  out[0] = d.x0, out[1] = d.y0;
  plane(oow[0], oow[1], oow[2], out + 2);
  for (int a = 0; a < count; ++a)
    plane(varyings[0][a] * oow[0], varyings[1][a] * oow[1], varyings[2][a] * oow[2], out + 5 + 3 * a);
}

// Rasterizes triangles [begin, end) in order, with GL_LESS against 24-bit
// depth. Each triangle that draws a pixel gets the next id from first_id and
// is appended to drawn (room for end - begin), drawn_count of them. Stops at
// the first triangle spanning 64 pixels or more (its edge functions need more
// than 32 bits) and returns its index, or end: the caller draws that one and
// calls again from the next.
std::size_t rasterize_triangles(const RasterInput& in, const RasterTarget& out, std::size_t begin, std::size_t end,
                                std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count);

// Phong's deferred pass over one tile: the varyings of each covered pixel,
// from its triangle's perspective-correct planes.
struct InterpolateInput {
  const std::uint32_t* depth;  // the tile's, tile_index order: covered where below 0xFFFFFF
  const std::uint32_t* ids;    // a covered pixel's triangle
  // Per triangle, `stride` floats from triangles + id * stride: vertex 0 in
  // pixel units (x0, y0), then planes of three floats (value, d/di, d/dj) over
  // pixel indices relative to it: q = 1/w, then each attribute / w.
  const float* triangles;
  std::uint32_t stride;
  int tx0, ty0;  // the tile's first pixel
};
constexpr int interpolated = 6;  // attributes: eye position and normal
// For the q-th covered pixel in tile_index order: out[a][q] = attribute a,
// computed as (p0 + p1 di + p2 dj) / (q0 + q1 di + q2 dj) is in that order of
// operations, and pixels[q] = its tile_index. Each output needs room for 16
// past the count, which it returns.
std::size_t interpolate_tile(const InterpolateInput& in, float* const out[], std::int32_t* pixels);

// The vertex stage's transform, n vertices of a mesh at once.
struct VertexInput {
  const float* positions;  // xyz a vertex, object space
  const float* normals;    // xyz a vertex; null where no output needs them
  std::size_t n;
  float eye_from_object[16];  // column-major, as glm
  float clip_from_eye[16];
  float normal_matrix[9];
  float guard;        // clip planes for x and y at +-guard w
  int width, height;  // the viewport
};
struct VertexOutput {
  std::int32_t* screen;    // 4 words a vertex, as in SetupInput (the marker where outside)
  std::uint8_t* outcodes;  // bit p: outside clip plane p (near, far, left, right, bottom, top)
  float* eye_and_normal;   // 6 floats a vertex (eye position, unit normal), or null
  float *px, *py, *pz, *nx, *ny, *nz;  // the same, structure of arrays, or null
};

// What the scalar definition computes, bit for bit: glm's products and sums
// in glm's order (this file is built without contracting them into FMAs),
// the viewport transform, snapping (round to nearest even) and GL_NORMALIZE.
void transform_vertices(const VertexInput& in, const VertexOutput& out);

// Triangles of one mesh as setup reads them, after the vertex stage.
struct SetupInput {
  const std::uint32_t* indices;  // 3 a triangle
  std::uint32_t base;            // added to every index (below 2^29)
  std::uint32_t vertices;        // the mesh's vertices: an index at or past it stops setup (below 2^29)
  // 4 words a vertex: x and y snapped to 1/256 pixel, then z and 1/w as float
  // bits; x is INT32_MIN where the vertex is outside the clip volume.
  const std::int32_t* screen;
  int width, height;
  // The binned record's info for triangle t: (first_info + t info_step) | front.
  std::uint32_t first_info, info_step;
  int tiles_x;  // tiles of raster_tile_size pixels a row
};

// What setup keeps of n triangles, in order: room for n + 16 of each.
struct SetupOutput {
  // Drawn: the record to bin. Undecided (a vertex outside the clip volume or
  // far outside the viewport, for the scalar path): the triangle's vertices
  // as given, and its offset from the first as info.
  BinnedTriangle* triangles;
  // The one tile a drawn triangle's box touches; several_tiles (see box), or undecided.
  std::int32_t* tile;
  // The pixels the box covers in the viewport, inclusive.
  std::int32_t *i_lo, *i_hi, *j_lo, *j_hi;
  // Set to the first triangle with an index past the mesh's vertices, where
  // setup stopped (before reading any of its vertices); else left as it is.
  std::size_t* past;
};
constexpr std::int32_t several_tiles = -1, undecided = -2;

// Decides n triangles as the scalar setup would, and returns how many it keeps
// (those not culled as degenerate, off screen, or between the samples). A
// vertex's z is a number wherever its x and y are below 2^24 in magnitude (as
// the vertex stage leaves them: a NaN depth comes with a NaN x).
std::size_t setup_triangles(const SetupInput& in, std::size_t n, const SetupOutput& out);

}  // namespace glint
