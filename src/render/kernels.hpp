// The lighting equation as a SIMD kernel over many points at once (Google
// Highway, dispatched at run time to the best target the CPU has). It computes
// exactly what glint::shade defines, and is tested against it.
#pragma once

#include "glint/shading.hpp"

#include <cstddef>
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
constexpr int raster_tile_size = 64;
constexpr int tile_index(int i, int j) noexcept {
  return ((j >> 2) * (raster_tile_size / 4) + (i >> 2)) * 16 + (j & 3) * 4 + (i & 3);
}

// A small triangle (bounding box under 64 pixels) in one tile, in tile-local
// pixel indices (i, j): inside where every E_k = c_k + a_k i + b_k j >= 0 (the
// fill rule is already folded into c_k); depth z = zc + za i + zb j.
struct StampTriangle {
  std::int32_t c[3], a[3], b[3];
  float zc, za, zb;
  int x0, y0, x1, y1;  // bounding box in the tile, inclusive
  std::uint32_t id;    // written to the triangle buffer where the depth test passes
  std::uint32_t zmin;  // no pixel of the triangle has a smaller 24-bit depth
};

// Rasterizes with GL_LESS against 24-bit depth; returns whether any pixel
// passed. block_max holds the largest depth of each 4 x 4 block of the tile:
// blocks whose largest depth is at most zmin are skipped, and it is kept up to date.
bool rasterize_stamps(const StampTriangle& t, std::uint32_t* depth, std::uint32_t* ids, std::uint32_t* block_max);

// Triangles of one mesh as setup reads them, after the vertex stage.
struct SetupInput {
  const std::uint32_t* indices;  // 3 a triangle
  std::uint32_t base;            // added to every index (below 2^29)
  // 4 words a vertex: x and y snapped to 1/256 pixel, then z and 1/w as float
  // bits; x is INT32_MIN where the vertex is outside the clip volume.
  const std::int32_t* screen;
  int width, height;
};

// What setup makes of a triangle.
enum SetupStatus : std::int32_t {
  setup_culled = 0,     // draws nothing: degenerate, off screen, between the samples, or a NaN depth
  setup_front = 1,      // drawn, counter-clockwise in window coordinates
  setup_back = 2,       // drawn, clockwise
  setup_undecided = 3,  // a vertex outside the clip volume or far outside the viewport: the scalar path decides
};

// Decides n triangles as the scalar setup would: status[t], and for drawn
// ones the pixels their bounding box covers in the viewport, inclusive, in
// box[t], box[n + t], box[2n + t], box[3n + t] (i_lo, i_hi, j_lo, j_hi).
void setup_triangles(const SetupInput& in, std::size_t n, std::int32_t* status, std::int32_t* box);

}  // namespace glint
