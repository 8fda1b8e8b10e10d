// The lighting kernel: the lighting equation over many points at once. Its
// scalar definition is glint::shade (shading/shading.cpp).
// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels/shade.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "render/kernels/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {

// The products of the material's colors and a light's (or the global
// ambient), made once for all the points (in float, as for each point).
struct LightProducts {
  float ambient[3], diffuse[3], specular[3];
};

// One vector of points; `products` holds each light's, then the global ambient's.
HWY_INLINE void ShadeVector(D d, const KernelLights& lights, const LightProducts* products, const KernelMaterial& m,
                            IlluminationModel model, const LightModel& lm, const float* px, const float* py,
                            const float* pz, const float* nx, const float* ny, const float* nz,
                            const float* const colors[3], bool color_ambient, bool color_diffuse, bool negate,
                            bool normalize, bool clamp, float* r, float* g, float* b, float* sr, float* sg, float* sb) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  // The material's ambient or diffuse color c times a light's color x (made
  // beforehand: product); per point where the points carry their colors.
  V C[3] = {zero, zero, zero};
  if (color_ambient || color_diffuse)
    for (int k = 0; k < 3; ++k) C[k] = hn::LoadU(d, colors[k]);
  const auto ambient = [&](int k, float x, float product) {
    return color_ambient ? hn::Mul(C[k], hn::Set(d, x)) : hn::Set(d, product);
  };
  const auto diffuse_of = [&](int k, float x, float product) {
    return color_diffuse ? hn::Mul(C[k], hn::Set(d, x)) : hn::Set(d, product);
  };
  const LightProducts& global = products[lights.size()];
  const V Px = hn::LoadU(d, px), Py = hn::LoadU(d, py), Pz = hn::LoadU(d, pz);
  V Nx = hn::LoadU(d, nx), Ny = hn::LoadU(d, ny), Nz = hn::LoadU(d, nz);
  if (normalize) {
    const V len2 = hn::MulAdd(Nx, Nx, hn::MulAdd(Ny, Ny, hn::Mul(Nz, Nz)));
    const V inv = hn::IfThenElseZero(hn::Gt(len2, zero), hn::Div(one, hn::Sqrt(len2)));
    const V keep = hn::IfThenElse(hn::Gt(len2, zero), inv, one);
    Nx = hn::Mul(Nx, keep), Ny = hn::Mul(Ny, keep), Nz = hn::Mul(Nz, keep);
  }
  if (negate) Nx = hn::Neg(Nx), Ny = hn::Neg(Ny), Nz = hn::Neg(Nz);

  // I = k_e + k_a I_La
  V R = hn::Set(d, m.emission[0]), G = hn::Set(d, m.emission[1]), B = hn::Set(d, m.emission[2]);
  V SR = zero, SG = zero, SB = zero;
  if (model != IlluminationModel::emissive) {
    R = hn::Add(R, ambient(0, lm.ambient.r, global.ambient[0]));
    G = hn::Add(G, ambient(1, lm.ambient.g, global.ambient[1]));
    B = hn::Add(B, ambient(2, lm.ambient.b, global.ambient[2]));
    // V: (0,0,1), or from the point towards the eye.
    V Vx = zero, Vy = zero, Vz = one;
    if (lm.local_viewer) {
      const V len2 = hn::MulAdd(Px, Px, hn::MulAdd(Py, Py, hn::Mul(Pz, Pz)));
      const auto ok = hn::Gt(len2, zero);
      const V inv = hn::IfThenElseZero(ok, hn::Div(hn::Set(d, -1.0f), hn::Sqrt(hn::IfThenElse(ok, len2, one))));
      Vx = hn::Mul(Px, inv), Vy = hn::Mul(Py, inv), Vz = hn::IfThenElse(ok, hn::Mul(Pz, inv), one);
    }
    const bool specular = model == IlluminationModel::blinn_phong || model == IlluminationModel::phong;
    for (std::size_t i = 0; i < lights.size(); ++i) {
      const KernelLight& l = lights[i];
      const LightProducts& lp = products[i];
      V Lx, Ly, Lz, scale = one;
      if (l.directional) {
        Lx = hn::Set(d, l.x), Ly = hn::Set(d, l.y), Lz = hn::Set(d, l.z);
      } else {
        const V vx = hn::Sub(hn::Set(d, l.x), Px), vy = hn::Sub(hn::Set(d, l.y), Py), vz = hn::Sub(hn::Set(d, l.z), Pz);
        const V d2 = hn::MulAdd(vx, vx, hn::MulAdd(vy, vy, hn::Mul(vz, vz)));
        const auto ok = hn::Gt(d2, zero);
        const V dist = hn::Sqrt(d2);
        const V inv = hn::Div(one, hn::IfThenElse(ok, dist, one));
        Lx = hn::IfThenElseZero(ok, hn::Mul(vx, inv));
        Ly = hn::IfThenElseZero(ok, hn::Mul(vy, inv));
        Lz = hn::IfThenElse(ok, hn::Mul(vz, inv), one);
        // att = 1 / (a + b d + c d^2)
        scale = hn::Div(one, hn::MulAdd(hn::Set(d, l.quadratic), d2,
                                        hn::MulAdd(hn::Set(d, l.linear), dist, hn::Set(d, l.constant))));
        if (l.spot) {
          // (max(-L.S, 0))^e inside the cone, 0 outside
          const V c = hn::Neg(
              hn::MulAdd(Lx, hn::Set(d, l.sx), hn::MulAdd(Ly, hn::Set(d, l.sy), hn::Mul(Lz, hn::Set(d, l.sz)))));
          const auto inside = hn::Ge(c, hn::Set(d, l.cos_cutoff));
          const V f = l.exponent == 0.0f ? one : Power(d, c, l.exponent);
          scale = hn::IfThenElseZero(inside, hn::Mul(scale, f));
        }
      }
      R = hn::MulAdd(scale, ambient(0, l.ambient[0], lp.ambient[0]), R);
      G = hn::MulAdd(scale, ambient(1, l.ambient[1], lp.ambient[1]), G);
      B = hn::MulAdd(scale, ambient(2, l.ambient[2], lp.ambient[2]), B);
      if (model == IlluminationModel::ambient) continue;
      const V ndl = hn::MulAdd(Nx, Lx, hn::MulAdd(Ny, Ly, hn::Mul(Nz, Lz)));
      const auto lit = hn::Gt(ndl, zero);  // B
      const V diffuse = hn::Mul(scale, hn::IfThenElseZero(lit, ndl));
      R = hn::MulAdd(diffuse, diffuse_of(0, l.diffuse[0], lp.diffuse[0]), R);
      G = hn::MulAdd(diffuse, diffuse_of(1, l.diffuse[1], lp.diffuse[1]), G);
      B = hn::MulAdd(diffuse, diffuse_of(2, l.diffuse[2], lp.diffuse[2]), B);
      if (!specular) continue;
      V cosine;
      if (model == IlluminationModel::phong) {
        // R = 2(N.L)N - L; (R.V)
        const V two_ndl = hn::Add(ndl, ndl);
        const V rx = hn::MulSub(two_ndl, Nx, Lx), ry = hn::MulSub(two_ndl, Ny, Ly), rz = hn::MulSub(two_ndl, Nz, Lz);
        cosine = hn::MulAdd(rx, Vx, hn::MulAdd(ry, Vy, hn::Mul(rz, Vz)));
      } else {
        V Hx, Hy, Hz;
        if (l.directional && !lm.local_viewer) {
          Hx = hn::Set(d, l.hx), Hy = hn::Set(d, l.hy), Hz = hn::Set(d, l.hz);
        } else {
          const V hx = hn::Add(Lx, Vx), hy = hn::Add(Ly, Vy), hz = hn::Add(Lz, Vz);
          const V len2 = hn::MulAdd(hx, hx, hn::MulAdd(hy, hy, hn::Mul(hz, hz)));
          const auto ok = hn::Gt(len2, zero);
          const V inv = hn::IfThenElseZero(ok, hn::Div(one, hn::Sqrt(hn::IfThenElse(ok, len2, one))));
          Hx = hn::Mul(hx, inv), Hy = hn::Mul(hy, inv), Hz = hn::Mul(hz, inv);
        }
        cosine = hn::MulAdd(Nx, Hx, hn::MulAdd(Ny, Hy, hn::Mul(Nz, Hz)));
      }
      const V f = m.shininess == 0.0f ? one : Power(d, hn::Max(cosine, zero), m.shininess);
      const V s = hn::Mul(scale, hn::IfThenElseZero(lit, f));
      SR = hn::MulAdd(s, hn::Set(d, lp.specular[0]), SR);
      SG = hn::MulAdd(s, hn::Set(d, lp.specular[1]), SG);
      SB = hn::MulAdd(s, hn::Set(d, lp.specular[2]), SB);
    }
  }
  // Unclamped (clamp false) for renders before clamping; sums are then left to the caller.
  const auto out = [&](V x) { return clamp ? Clamp01(d, x) : x; };
  if (lm.separate_specular || !clamp) {
    hn::StoreU(out(R), d, r), hn::StoreU(out(G), d, g), hn::StoreU(out(B), d, b);
    hn::StoreU(out(SR), d, sr), hn::StoreU(out(SG), d, sg), hn::StoreU(out(SB), d, sb);
  } else {
    hn::StoreU(Clamp01(d, hn::Add(R, SR)), d, r);
    hn::StoreU(Clamp01(d, hn::Add(G, SG)), d, g);
    hn::StoreU(Clamp01(d, hn::Add(B, SB)), d, b);
    hn::StoreU(zero, d, sr), hn::StoreU(zero, d, sg), hn::StoreU(zero, d, sb);
  }
}

// The image's bytes of primary + secondary, where in.packed asks for them.
HWY_INLINE void Pack(const KernelInput& in, const float* out) {
  if (!in.packed) return;
  const D d;
  const hn::RebindToSigned<D> di;
  const std::size_t lanes = hn::Lanes(d), n = in.n;
  const float *r = out, *g = r + n, *b = g + n, *sr = b + n, *sg = sr + n, *sb = sg + n;
  auto* packed = reinterpret_cast<std::int32_t*>(in.packed);
  std::size_t i = 0;
  const auto rgb = [&](std::size_t k) {
    const auto c = [&](const float* p, const float* s) { return hn::Add(hn::LoadU(d, p + k), hn::LoadU(d, s + k)); };
    return hn::Or(hn::Or(ToByte(d, c(r, sr)), hn::ShiftLeft<8>(ToByte(d, c(g, sg)))),
                  hn::ShiftLeft<16>(ToByte(d, c(b, sb))));
  };
  for (; i + lanes <= n; i += lanes) hn::StoreU(rgb(i), di, packed + i);
  for (; i < n; ++i) {  // the tail, as the scalar code rounds
    const auto byte = [](float c) {
      const float clamped = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
      return static_cast<std::uint32_t>(static_cast<int>(clamped * 255.0f + 0.5f));
    };
    in.packed[i] = byte(r[i] + sr[i]) | byte(g[i] + sg[i]) << 8 | byte(b[i] + sb[i]) << 16;
  }
}

void ShadePoints(const KernelLights& lights, const KernelMaterial& m, IlluminationModel model, const LightModel& lm,
                 const KernelInput& in, float* out) {
  const D d;
  const std::size_t lanes = hn::Lanes(d), n = in.n;
  float *r = out, *g = r + n, *b = g + n, *sr = b + n, *sg = sr + n, *sb = sg + n;
  const bool ca = in.colors[0] && in.color_ambient, cd = in.colors[0] && in.color_diffuse;
  LightProducts few[9];
  std::vector<LightProducts> many;
  LightProducts* products = few;
  if (lights.size() + 1 > std::size(few)) many.resize(lights.size() + 1), products = many.data();
  for (std::size_t l = 0; l < lights.size(); ++l)
    for (int k = 0; k < 3; ++k)
      products[l].ambient[k] = m.ambient[k] * lights[l].ambient[k],
      products[l].diffuse[k] = m.diffuse[k] * lights[l].diffuse[k],
      products[l].specular[k] = m.specular[k] * lights[l].specular[k];
  const float global[3] = {lm.ambient.r, lm.ambient.g, lm.ambient.b};
  for (int k = 0; k < 3; ++k) products[lights.size()].ambient[k] = m.ambient[k] * global[k];
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const float* const colors[3] = {ca || cd ? in.colors[0] + i : nullptr, ca || cd ? in.colors[1] + i : nullptr,
                                    ca || cd ? in.colors[2] + i : nullptr};
    ShadeVector(d, lights, products, m, model, lm, in.px + i, in.py + i, in.pz + i, in.nx + i, in.ny + i, in.nz + i,
                colors, ca, cd, in.negate, in.normalize, in.clamp, r + i, g + i, b + i, sr + i, sg + i, sb + i);
  }
  if (i == n) {
    Pack(in, out);
    return;
  }
  // The tail, through padded buffers.
  constexpr std::size_t tail_room = 64;  // lanes of the widest vector, at most
  HWY_ALIGN float buf[15][tail_room] = {};
  const float* src[6] = {in.px, in.py, in.pz, in.nx, in.ny, in.nz};
  for (int k = 0; k < 6; ++k) std::copy(src[k] + i, src[k] + n, buf[k]);
  if (ca || cd)
    for (int k = 0; k < 3; ++k) std::copy(in.colors[k] + i, in.colors[k] + n, buf[12 + k]);
  const float* const colors[3] = {buf[12], buf[13], buf[14]};
  ShadeVector(d, lights, products, m, model, lm, buf[0], buf[1], buf[2], buf[3], buf[4], buf[5], colors, ca, cd,
              in.negate, in.normalize, in.clamp, buf[6], buf[7], buf[8], buf[9], buf[10], buf[11]);
  float* dst[6] = {r, g, b, sr, sg, sb};
  for (int k = 0; k < 6; ++k) std::copy(buf[6 + k], buf[6 + k] + (n - i), dst[k] + i);
  Pack(in, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(ShadePoints);

void shade_points(const KernelLights& lights, const KernelMaterial& material, IlluminationModel model,
                  const LightModel& light_model, const KernelInput& in, float* out) {
  HWY_DYNAMIC_DISPATCH(ShadePoints)(lights, material, model, light_model, in, out);
}

KernelLights make_kernel_lights(const std::vector<Light>& eye_lights) {
  KernelLights out;
  for (const Light& l : eye_lights) {
    if (!l.enabled) continue;
    KernelLight k;
    k.directional = l.position.w == 0.0f;
    for (int c = 0; c < 3; ++c) k.ambient[c] = l.ambient[c], k.diffuse[c] = l.diffuse[c], k.specular[c] = l.specular[c];
    if (k.directional) {
      const float len =
          std::sqrt(l.position.x * l.position.x + l.position.y * l.position.y + l.position.z * l.position.z);
      if (len > 0.0f) k.x = l.position.x / len, k.y = l.position.y / len, k.z = l.position.z / len;
      const float hx = k.x, hy = k.y, hz = k.z + 1.0f, hl = std::sqrt(hx * hx + hy * hy + hz * hz);
      if (hl > 0.0f)
        k.hx = hx / hl, k.hy = hy / hl, k.hz = hz / hl;
      else
        k.hx = k.hy = k.hz = 0.0f;
    } else {
      k.x = l.position.x / l.position.w, k.y = l.position.y / l.position.w, k.z = l.position.z / l.position.w;
      k.constant = l.constant_attenuation, k.linear = l.linear_attenuation, k.quadratic = l.quadratic_attenuation;
      if (l.spot_cutoff != 180.0f) {
        k.spot = true;
        const float len = std::sqrt(l.spot_direction.x * l.spot_direction.x + l.spot_direction.y * l.spot_direction.y +
                                    l.spot_direction.z * l.spot_direction.z);
        k.sx = l.spot_direction.x / len, k.sy = l.spot_direction.y / len, k.sz = l.spot_direction.z / len;
        k.cos_cutoff = std::cos(l.spot_cutoff * 3.14159265358979f / 180.0f);
        k.exponent = l.spot_exponent;
      }
    }
    out.push_back(k);
  }
  return out;
}

KernelMaterial make_kernel_material(const Material& m) {
  KernelMaterial k;
  for (int c = 0; c < 3; ++c)
    k.emission[c] = m.emission[c], k.ambient[c] = m.ambient[c], k.diffuse[c] = m.diffuse[c],
    k.specular[c] = m.specular[c];
  k.shininess = m.shininess;
  return k;
}

}  // namespace glint
#endif  // HWY_ONCE
