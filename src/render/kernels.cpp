// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "render/kernels.hpp"

#include <algorithm>
#include <cmath>

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;

// x^y as GL lighting defines it, for y > 0: 0 for x <= 0. Whole exponents up
// to 1024 (the usual shininess and spot exponents) by repeated squaring,
// others as exp(y log x).
HWY_INLINE V Power(D d, V x, float y) {
  if (y >= 1.0f && y <= 1024.0f && y == std::floor(y)) {
    // A square below 1e-18 is taken as 0 (its next square would be below
    // 1e-36), so that no product is ever a slow subnormal: the result is
    // x^m >= (that square)^2 >= 1e-36 or 0, far below what a channel shows.
    auto n = static_cast<unsigned>(y);
    const V tiny = hn::Set(d, 1e-18f);
    V result = hn::Set(d, 1.0f), square = hn::Max(x, hn::Zero(d));
    for (;;) {
      if (n & 1u) result = hn::Mul(result, square);
      n >>= 1;
      if (!n) return result;
      square = hn::Mul(square, square);
      square = hn::IfThenZeroElse(hn::Lt(square, tiny), square);
    }
  }
  const auto positive = hn::Gt(x, hn::Zero(d));
  const V safe = hn::IfThenElse(positive, x, hn::Set(d, 1.0f));
  // Clamp the exponent where exp underflows: the result is 0 in float anyway.
  const V e = hn::Max(hn::Mul(hn::Set(d, y), hn::Log(d, safe)), hn::Set(d, -103.0f));
  return hn::IfThenElseZero(positive, hn::Exp(d, e));
}

HWY_INLINE V Clamp01(D d, V x) { return hn::Min(hn::Max(x, hn::Zero(d)), hn::Set(d, 1.0f)); }

// One vector of points.
HWY_INLINE void ShadeVector(D d, const KernelLights& lights, const KernelMaterial& m, IlluminationModel model,
                            const LightModel& lm, const float* px, const float* py, const float* pz, const float* nx,
                            const float* ny, const float* nz, bool negate, bool normalize, bool clamp, float* r, float* g, float* b,
                            float* sr, float* sg, float* sb) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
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
    R = hn::Add(R, hn::Set(d, m.ambient[0] * lm.ambient.r));
    G = hn::Add(G, hn::Set(d, m.ambient[1] * lm.ambient.g));
    B = hn::Add(B, hn::Set(d, m.ambient[2] * lm.ambient.b));
    // V: (0,0,1), or from the point towards the eye.
    V Vx = zero, Vy = zero, Vz = one;
    if (lm.local_viewer) {
      const V len2 = hn::MulAdd(Px, Px, hn::MulAdd(Py, Py, hn::Mul(Pz, Pz)));
      const auto ok = hn::Gt(len2, zero);
      const V inv = hn::IfThenElseZero(ok, hn::Div(hn::Set(d, -1.0f), hn::Sqrt(hn::IfThenElse(ok, len2, one))));
      Vx = hn::Mul(Px, inv), Vy = hn::Mul(Py, inv), Vz = hn::IfThenElse(ok, hn::Mul(Pz, inv), one);
    }
    const bool specular = model == IlluminationModel::blinn_phong || model == IlluminationModel::phong;
    for (const KernelLight& l : lights) {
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
      R = hn::MulAdd(scale, hn::Set(d, m.ambient[0] * l.ambient[0]), R);
      G = hn::MulAdd(scale, hn::Set(d, m.ambient[1] * l.ambient[1]), G);
      B = hn::MulAdd(scale, hn::Set(d, m.ambient[2] * l.ambient[2]), B);
      if (model == IlluminationModel::ambient) continue;
      const V ndl = hn::MulAdd(Nx, Lx, hn::MulAdd(Ny, Ly, hn::Mul(Nz, Lz)));
      const auto lit = hn::Gt(ndl, zero);  // B
      const V diffuse = hn::Mul(scale, hn::IfThenElseZero(lit, ndl));
      R = hn::MulAdd(diffuse, hn::Set(d, m.diffuse[0] * l.diffuse[0]), R);
      G = hn::MulAdd(diffuse, hn::Set(d, m.diffuse[1] * l.diffuse[1]), G);
      B = hn::MulAdd(diffuse, hn::Set(d, m.diffuse[2] * l.diffuse[2]), B);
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
      SR = hn::MulAdd(s, hn::Set(d, m.specular[0] * l.specular[0]), SR);
      SG = hn::MulAdd(s, hn::Set(d, m.specular[1] * l.specular[1]), SG);
      SB = hn::MulAdd(s, hn::Set(d, m.specular[2] * l.specular[2]), SB);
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

void ShadePoints(const KernelLights& lights, const KernelMaterial& m, IlluminationModel model, const LightModel& lm,
                 const KernelInput& in, float* out) {
  const D d;
  const std::size_t lanes = hn::Lanes(d), n = in.n;
  float *r = out, *g = r + n, *b = g + n, *sr = b + n, *sg = sr + n, *sb = sg + n;
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes)
    ShadeVector(d, lights, m, model, lm, in.px + i, in.py + i, in.pz + i, in.nx + i, in.ny + i, in.nz + i, in.negate,
                in.normalize, in.clamp, r + i, g + i, b + i, sr + i, sg + i, sb + i);
  if (i == n) return;
  // The tail, through padded buffers.
  constexpr std::size_t max_lanes = 64;
  HWY_ALIGN float buf[12][max_lanes] = {};
  const float* src[6] = {in.px, in.py, in.pz, in.nx, in.ny, in.nz};
  for (int k = 0; k < 6; ++k) std::copy(src[k] + i, src[k] + n, buf[k]);
  ShadeVector(d, lights, m, model, lm, buf[0], buf[1], buf[2], buf[3], buf[4], buf[5], in.negate, in.normalize, in.clamp, buf[6],
              buf[7], buf[8], buf[9], buf[10], buf[11]);
  float* dst[6] = {r, g, b, sr, sg, sb};
  for (int k = 0; k < 6; ++k) std::copy(buf[6 + k], buf[6 + k] + (n - i), dst[k] + i);
}

// Stamps of 4 x (lanes / 4) pixels, inside one 4 x 4 block of the tile.
bool RasterizeStamps(const StampTriangle& t, std::uint32_t* depth, std::uint32_t* ids, std::uint32_t* block_max) {
  const hn::CappedTag<std::int32_t, 16> di;
  const hn::Rebind<float, decltype(di)> df;
  const int lanes = static_cast<int>(hn::Lanes(di));
  if (lanes < 4) {
    // Targets narrower than a stamp row (HWY_SCALAR): pixel by pixel.
    bool drawn = false;
    for (int y = t.y0; y <= t.y1; ++y)
      for (int x = t.x0; x <= t.x1; ++x) {
        const int block = tile_index(x, y & ~3) >> 4;
        if (block_max[block] <= t.zmin) continue;
        const std::int32_t e0 = t.c[0] + t.a[0] * x + t.b[0] * y, e1 = t.c[1] + t.a[1] * x + t.b[1] * y,
                           e2 = t.c[2] + t.a[2] * x + t.b[2] * y;
        if ((e0 | e1 | e2) < 0) continue;
        const float z = std::min(std::max(t.zc + t.za * float(x) + t.zb * float(y), 0.0f), 1.0f);
        const auto d = static_cast<std::uint32_t>(static_cast<std::int32_t>(z * 16777215.0f + 0.5f));
        const int p = tile_index(x, y);
        if (d < depth[p]) {
          depth[p] = d, ids[p] = t.id, drawn = true;
          block_max[block] = *std::max_element(depth + block * 16, depth + block * 16 + 16);
        }
      }
    return drawn;
  }
  const int rows = lanes / 4;
  const auto iota = hn::Iota(di, 0);
  const auto lx = hn::And(iota, hn::Set(di, 3)), ly = hn::ShiftRight<2>(iota);
  const auto off0 = hn::Add(hn::Mul(lx, hn::Set(di, t.a[0])), hn::Mul(ly, hn::Set(di, t.b[0])));
  const auto off1 = hn::Add(hn::Mul(lx, hn::Set(di, t.a[1])), hn::Mul(ly, hn::Set(di, t.b[1])));
  const auto off2 = hn::Add(hn::Mul(lx, hn::Set(di, t.a[2])), hn::Mul(ly, hn::Set(di, t.b[2])));
  const auto flx = hn::ConvertTo(df, lx), fly = hn::ConvertTo(df, ly);
  const auto zoff = hn::MulAdd(flx, hn::Set(df, t.za), hn::Mul(fly, hn::Set(df, t.zb)));
  const auto id = hn::Set(di, static_cast<std::int32_t>(t.id));
  const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), scale = hn::Set(df, 16777215.0f), half = hn::Set(df, 0.5f);
  bool any = false;
  for (int y = t.y0 & ~(rows - 1); y <= t.y1; y += rows) {
    for (int x = t.x0 & ~3; x <= t.x1; x += 4) {
      const int block = tile_index(x, y & ~3) >> 4;
      if (block_max[block] <= t.zmin) continue;  // hidden: nothing here can pass GL_LESS
      const auto e0 = hn::Add(hn::Set(di, t.c[0] + t.a[0] * x + t.b[0] * y), off0);
      const auto e1 = hn::Add(hn::Set(di, t.c[1] + t.a[1] * x + t.b[1] * y), off1);
      const auto e2 = hn::Add(hn::Set(di, t.c[2] + t.a[2] * x + t.b[2] * y), off2);
      const auto inside = hn::Gt(hn::Or(hn::Or(e0, e1), e2), hn::Set(di, -1));  // all E >= 0
      if (hn::AllFalse(di, inside)) continue;
      auto z = hn::Add(hn::Set(df, t.zc + t.za * float(x) + t.zb * float(y)), zoff);
      z = hn::Min(hn::Max(z, zero), one);
      // Depths are below 2^24 and compare alike as signed integers.
      const auto d = hn::ConvertTo(di, hn::MulAdd(z, scale, half));
      std::int32_t* dp = reinterpret_cast<std::int32_t*>(depth) + tile_index(x, y);
      std::int32_t* ip = reinterpret_cast<std::int32_t*>(ids) + tile_index(x, y);
      const auto old = hn::Load(di, dp);
      const auto pass = hn::And(inside, hn::Lt(d, old));  // GL_LESS
      if (hn::AllFalse(di, pass)) continue;
      any = true;
      hn::Store(hn::IfThenElse(pass, d, old), di, dp);
      hn::Store(hn::IfThenElse(pass, id, hn::Load(di, ip)), di, ip);
      const std::int32_t* bp = reinterpret_cast<const std::int32_t*>(depth) + block * 16;
      auto m = hn::Load(di, bp);
      for (int k = lanes; k < 16; k += lanes) m = hn::Max(m, hn::Load(di, bp + k));
      block_max[block] = static_cast<std::uint32_t>(hn::GetLane(hn::MaxOfLanes(di, m)));
    }
  }
  return any;
}

// Triangle setup, a vector of triangles at once, in double: snapped
// coordinates below 2^24 make every product and difference below exact.
void SetupTriangles(const SetupInput& in, std::size_t n, std::int32_t* status, std::int32_t* box) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int32_t, decltype(dd)> di;
  const hn::Rebind<float, decltype(dd)> df;
  using VD = hn::Vec<decltype(dd)>;
  const std::size_t lanes = hn::Lanes(dd);
  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0), subpixel = hn::Set(dd, 256.0);
  const VD inv_subpixel = hn::Set(dd, 1.0 / 256.0), limit = hn::Set(dd, 16777216.0);
  const VD last_i = hn::Set(dd, in.width - 1.0), last_j = hn::Set(dd, in.height - 1.0);
  const auto base = hn::Set(di, static_cast<std::int32_t>(in.base));
  const auto word_y = hn::Set(di, 1), word_z = hn::Set(di, 2);
  const float* screen_f = reinterpret_cast<const float*>(in.screen);
  const auto* indices = reinterpret_cast<const std::int32_t*>(in.indices);
  std::size_t t = 0;
  for (; t + lanes <= n; t += lanes) {
    // Vertices are scattered: fetch those of a few vectors ahead.
    constexpr std::size_t ahead = 16;
    for (std::size_t k = 3 * (t + ahead); k < 3 * std::min(n, t + ahead + lanes); ++k)
      __builtin_prefetch(in.screen + 4 * (std::size_t{in.base} + in.indices[k]));
    hn::Vec<decltype(di)> v[3];
    hn::LoadInterleaved3(di, indices + 3 * t, v[0], v[1], v[2]);
    VD x[3], y[3];
    auto depth_ok = hn::Eq(zero, zero);
    VD big = zero;
    for (int k = 0; k < 3; ++k) {
      const auto word = hn::ShiftLeft<2>(hn::Add(v[k], base));
      x[k] = hn::PromoteTo(dd, hn::GatherIndex(di, in.screen, word));
      y[k] = hn::PromoteTo(dd, hn::GatherIndex(di, in.screen, hn::Add(word, word_y)));
      const VD z = hn::PromoteTo(dd, hn::GatherIndex(df, screen_f, hn::Add(word, word_z)));
      depth_ok = hn::And(depth_ok, hn::Eq(z, z));  // not NaN
      big = hn::Max(big, hn::Max(hn::Abs(x[k]), hn::Abs(y[k])));
    }
    const auto fast = hn::Lt(big, limit);  // also false for the outside marker
    const VD area = hn::Sub(hn::Mul(hn::Sub(x[1], x[0]), hn::Sub(y[2], y[0])),
                            hn::Mul(hn::Sub(x[2], x[0]), hn::Sub(y[1], y[0])));
    const VD i_lo = hn::Max(hn::Ceil(hn::Mul(hn::Min(x[0], hn::Min(x[1], x[2])), inv_subpixel)), zero);
    const VD i_hi = hn::Min(hn::Floor(hn::Mul(hn::Max(x[0], hn::Max(x[1], x[2])), inv_subpixel)), last_i);
    const VD j_lo = hn::Max(hn::Ceil(hn::Mul(hn::Min(y[0], hn::Min(y[1], y[2])), inv_subpixel)), zero);
    const VD j_hi = hn::Min(hn::Floor(hn::Mul(hn::Max(y[0], hn::Max(y[1], y[2])), inv_subpixel)), last_j);
    auto drawn = hn::And(hn::And(hn::Ne(area, zero), depth_ok), hn::And(hn::Le(i_lo, i_hi), hn::Le(j_lo, j_hi)));
    // A box of at most 2 x 2 samples: drawn only where a sample is inside, by
    // the rasterizer's edge functions and fill rule.
    const auto tiny = hn::And(hn::Le(hn::Sub(i_hi, i_lo), one), hn::Le(hn::Sub(j_hi, j_lo), one));
    if (!hn::AllFalse(dd, hn::And(drawn, tiny))) {
      const auto cw = hn::Lt(area, zero);  // taken counter-clockwise
      const VD X[3] = {x[0], hn::IfThenElse(cw, x[2], x[1]), hn::IfThenElse(cw, x[1], x[2])};
      const VD Y[3] = {y[0], hn::IfThenElse(cw, y[2], y[1]), hn::IfThenElse(cw, y[1], y[2])};
      auto covered = hn::Ne(zero, zero);
      for (int s = 0; s < 4; ++s) {
        const VD i = (s & 1) ? hn::Add(i_lo, one) : i_lo, j = (s & 2) ? hn::Add(j_lo, one) : j_lo;
        auto inside = hn::And(hn::Le(i, i_hi), hn::Le(j, j_hi));
        const VD px = hn::Mul(i, subpixel), py = hn::Mul(j, subpixel);
        for (int k = 0; k < 3; ++k) {
          const int a = k, b = (k + 1) % 3;
          const VD dx = hn::Sub(X[b], X[a]), dy = hn::Sub(Y[b], Y[a]);
          const VD e = hn::Sub(hn::Mul(dx, hn::Sub(py, Y[a])), hn::Mul(dy, hn::Sub(px, X[a])));
          const auto owns_edge = hn::Or(hn::Lt(dy, zero), hn::And(hn::Eq(dy, zero), hn::Gt(dx, zero)));
          inside = hn::And(inside, hn::Or(hn::Gt(e, zero), hn::And(hn::Eq(e, zero), owns_edge)));
        }
        covered = hn::Or(covered, inside);
      }
      drawn = hn::And(drawn, hn::Or(hn::Not(tiny), covered));
    }
    VD code = hn::IfThenElseZero(drawn, hn::IfThenElse(hn::Gt(area, zero), one, hn::Set(dd, 2.0)));
    code = hn::IfThenElse(fast, code, hn::Set(dd, 3.0));
    hn::StoreU(hn::DemoteTo(di, code), di, status + t);
    hn::StoreU(hn::DemoteTo(di, i_lo), di, box + t);
    hn::StoreU(hn::DemoteTo(di, i_hi), di, box + n + t);
    hn::StoreU(hn::DemoteTo(di, j_lo), di, box + 2 * n + t);
    hn::StoreU(hn::DemoteTo(di, j_hi), di, box + 3 * n + t);
  }
  for (; t < n; ++t) status[t] = setup_undecided;
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(ShadePoints);
HWY_EXPORT(RasterizeStamps);
HWY_EXPORT(SetupTriangles);

void setup_triangles(const SetupInput& in, std::size_t n, std::int32_t* status, std::int32_t* box) {
  HWY_DYNAMIC_DISPATCH(SetupTriangles)(in, n, status, box);
}

bool rasterize_stamps(const StampTriangle& t, std::uint32_t* depth, std::uint32_t* ids, std::uint32_t* block_max) {
  return HWY_DYNAMIC_DISPATCH(RasterizeStamps)(t, depth, ids, block_max);
}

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
