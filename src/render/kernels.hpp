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
  bool spot = false;              // a positional light with cutoff < 180
  float x = 0, y = 0, z = 1;      // unit L (directional) or the position (positional)
  float hx = 0, hy = 0, hz = 1;   // directional, non-local viewer: unit H = normalize(L + (0,0,1))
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
};

// Writes 6 planes of n floats to `out`: the clamped primary r, g, b, then the
// clamped secondary (separate specular; zero otherwise) r, g, b.
void shade_points(const KernelLights& lights, const KernelMaterial& material, IlluminationModel model,
                  const LightModel& light_model, const KernelInput& in, float* out);

}  // namespace glint
