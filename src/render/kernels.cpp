// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/cache_control.h>
#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "render/kernels.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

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

// round(clamp(c, 0, 1) * 255), NaN giving 0, as the image's bytes.
template <class DF, class VF>
HWY_INLINE auto ToByte(DF df, VF c) {
  const hn::RebindToSigned<DF> di;
  return hn::ConvertTo(di, hn::Add(hn::Mul(Clamp01(df, c), hn::Set(df, 255.0f)), hn::Set(df, 0.5f)));
}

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
    return hn::Or(hn::Or(ToByte(d, c(r, sr)), hn::ShiftLeft<8>(ToByte(d, c(g, sg)))), hn::ShiftLeft<16>(ToByte(d, c(b, sb))));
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
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes)
    ShadeVector(d, lights, m, model, lm, in.px + i, in.py + i, in.pz + i, in.nx + i, in.ny + i, in.nz + i, in.negate,
                in.normalize, in.clamp, r + i, g + i, b + i, sr + i, sg + i, sb + i);
  if (i == n) {
    Pack(in, out);
    return;
  }
  // The tail, through padded buffers.
  constexpr std::size_t max_lanes = 64;
  HWY_ALIGN float buf[12][max_lanes] = {};
  const float* src[6] = {in.px, in.py, in.pz, in.nx, in.ny, in.nz};
  for (int k = 0; k < 6; ++k) std::copy(src[k] + i, src[k] + n, buf[k]);
  ShadeVector(d, lights, m, model, lm, buf[0], buf[1], buf[2], buf[3], buf[4], buf[5], in.negate, in.normalize, in.clamp, buf[6],
              buf[7], buf[8], buf[9], buf[10], buf[11]);
  float* dst[6] = {r, g, b, sr, sg, sb};
  for (int k = 0; k < 6; ++k) std::copy(buf[6 + k], buf[6 + k] + (n - i), dst[k] + i);
  Pack(in, out);
}

// The plane through f0, f1, f2 at the vertices: f0 + lambda_1 (f1 - f0) + lambda_2 (f2 - f0).
struct PlaneCoefficients {
  V a1, b1, a2, b2;
};
HWY_INLINE void StorePlane(D d, const PlaneCoefficients& p, V f0, V f1, V f2, float* out, std::size_t stride) {
  const V d1 = hn::Sub(f1, f0), d2 = hn::Sub(f2, f0);
  hn::Store(f0, d, out);
  hn::Store(hn::Add(hn::Mul(p.a1, d1), hn::Mul(p.a2, d2)), d, out + stride);
  hn::Store(hn::Add(hn::Mul(p.b1, d1), hn::Mul(p.b2, d2)), d, out + 2 * stride);
}

constexpr std::size_t max_lanes = HWY_MAX_BYTES / sizeof(float);

// What setup found for each triangle of a group, one lane each.
struct RasterGroup {
  HWY_ALIGN std::int32_t code[max_lanes];  // 0: draws nothing here, 1: stamps, 2: too large, 3: by samples
  HWY_ALIGN std::int32_t x0[max_lanes], x1[max_lanes], y0[max_lanes], y1[max_lanes];  // box in the tile
  HWY_ALIGN std::int32_t zmin[max_lanes];
  HWY_ALIGN std::int32_t ea[3][max_lanes], eb[3][max_lanes], ec[3][max_lanes];  // E_k = ec + ea i + eb j
  HWY_ALIGN float zc[max_lanes], za[max_lanes], zb[max_lanes];
  HWY_ALIGN float fx0[max_lanes], fy0[max_lanes], a1[max_lanes], b1[max_lanes], a2[max_lanes], b2[max_lanes];
  HWY_ALIGN float w[3][max_lanes];  // each vertex's 1/w, where the planes are written
  // Perspective-correct color planes over pixel indices relative to vertex 0:
  // q = 1/w, then rgb / w (and the secondary's): value, d/di, d/dj.
  HWY_ALIGN float plane[7][3][max_lanes];
  std::uint32_t flat[max_lanes];  // flat shading: the packed color
  // Boxes of at most 3 x 3 samples (code 3), sample s at (x0 + s % 3, y0 + s / 3):
  HWY_ALIGN std::int32_t cover[max_lanes];            // bit s: inside the triangle and the box
  HWY_ALIGN std::int32_t sample_depth[9][max_lanes];  // 24-bit
  HWY_ALIGN std::int32_t sample_color[9][max_lanes];  // gouraud: packed RGB
};

// Triangles whose box is at most this many samples a side are drawn sample
// by sample.
constexpr int sample_side = 3;

// A stamp of the rasterizer: `width` pixels of a row (at most 4), `rows`
// rows, inside one 4 x 4 block of the tile.
struct StampShape {
  int width, rows, width_shift;
};
HWY_INLINE StampShape Stamp() {
  const hn::CappedTag<std::int32_t, 16> di;
  const int lanes = static_cast<int>(hn::Lanes(di));
  const int width = std::min(lanes, 4);
  return {width, lanes / width, width == 4 ? 2 : width == 2 ? 1 : 0};
}

// A stamp's lanes: each one's column lx and row ly in it.
using StampTag = hn::CappedTag<std::int32_t, 16>;
using StampInt = hn::Vec<StampTag>;
using StampFloat = hn::Vec<hn::Rebind<float, StampTag>>;
struct StampLanes {
  StampInt lx, ly;
};
HWY_INLINE StampLanes LanesOf(const StampShape& stamp) {
  const StampTag di;
  const auto iota = hn::Iota(di, 0);
  return {hn::And(iota, hn::Set(di, stamp.width - 1)), hn::ShiftRightSame(iota, stamp.width_shift)};
}

// The largest of 4 x 4 block b's depths (tile_index order), loaded.
HWY_INLINE std::uint32_t BlockMax(const std::uint32_t* depth, int b) {
  const StampTag di;
  const std::int32_t* bp = reinterpret_cast<const std::int32_t*>(depth) + b * 16;
  auto m = hn::Load(di, bp);
  for (int k = static_cast<int>(hn::Lanes(di)); k < 16; k += static_cast<int>(hn::Lanes(di)))
    m = hn::Max(m, hn::Load(di, bp + k));
  return static_cast<std::uint32_t>(hn::GetLane(hn::MaxOfLanes(di, m)));
}

// Sets up one group of lanes triangles (past m, copies of the last).
HWY_INLINE void SetupGroup(const RasterInput& in, const BinnedTriangle* tris, RasterGroup& g) {
  const D df;
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  const auto* words = reinterpret_cast<const std::int32_t*>(tris);
  VI v[3], info;
  hn::LoadInterleaved4(di, words, v[0], v[1], v[2], info);
  const VI count = hn::Set(di, static_cast<std::int32_t>(in.vertex_count));
  const VI delta = hn::Set(di, static_cast<std::int32_t>(in.clip_base) - static_cast<std::int32_t>(in.vertex_count));
  const VI ox = hn::Set(di, in.tx0 * 256), oy = hn::Set(di, in.ty0 * 256);
  VI X[3], Y[3];
  V Z[3], W[3];
  for (int k = 0; k < 3; ++k) {
    v[k] = hn::IfThenElse(hn::Lt(v[k], count), v[k], hn::Add(v[k], delta));
#if HWY_TARGET == HWY_SCALAR
    const float* screen_f = reinterpret_cast<const float*>(in.screen);
    const VI word = hn::ShiftLeft<2>(v[k]);
    X[k] = hn::Sub(hn::GatherIndex(di, in.screen, word), ox);  // relative to the tile
    Y[k] = hn::Sub(hn::GatherIndex(di, in.screen, hn::Add(word, hn::Set(di, 1))), oy);
    Z[k] = hn::GatherIndex(df, screen_f, hn::Add(word, hn::Set(di, 2)));
    W[k] = hn::GatherIndex(df, screen_f, hn::Add(word, hn::Set(di, 3)));
#else
    // Two words a 64-bit lane (x, y, then z, w): half the gathered lanes.
    const hn::Repartition<std::int64_t, D> dl;
    const hn::Half<decltype(di)> dh;
    const auto lo = hn::ShiftLeft<1>(hn::PromoteTo(dl, hn::LowerHalf(dh, v[k])));
    const auto hi = hn::ShiftLeft<1>(hn::PromoteTo(dl, hn::UpperHalf(dh, v[k])));
    const auto* pairs = reinterpret_cast<const std::int64_t*>(in.screen);
    const VI xy_lo = hn::BitCast(di, hn::GatherIndex(dl, pairs, lo));
    const VI xy_hi = hn::BitCast(di, hn::GatherIndex(dl, pairs, hi));
    const V zw_lo = hn::BitCast(df, hn::GatherIndex(dl, pairs, hn::Add(lo, hn::Set(dl, 1))));
    const V zw_hi = hn::BitCast(df, hn::GatherIndex(dl, pairs, hn::Add(hi, hn::Set(dl, 1))));
    X[k] = hn::Sub(hn::ConcatEven(di, xy_hi, xy_lo), ox);  // relative to the tile
    Y[k] = hn::Sub(hn::ConcatOdd(di, xy_hi, xy_lo), oy);
    Z[k] = hn::ConcatEven(df, zw_hi, zw_lo);
    W[k] = hn::ConcatOdd(df, zw_hi, zw_lo);
#endif
  }
  const VI min_x = hn::Min(X[0], hn::Min(X[1], X[2])), max_x = hn::Max(X[0], hn::Max(X[1], X[2]));
  const VI min_y = hn::Min(Y[0], hn::Min(Y[1], Y[2])), max_y = hn::Max(Y[0], hn::Max(Y[1], Y[2]));
  const VI span = hn::Set(di, raster_tile_size * 256 - 1);
  const auto large = hn::Or(hn::Gt(hn::Sub(max_x, min_x), span), hn::Gt(hn::Sub(max_y, min_y), span));
  // The samples the box covers: ceil and floor of coordinate / 256.
  const VI zero_i = hn::Zero(di), round_up = hn::Set(di, 255);
  const VI x0 = hn::Max(hn::ShiftRight<8>(hn::Add(min_x, round_up)), zero_i);
  const VI x1 = hn::Min(hn::ShiftRight<8>(max_x), hn::Set(di, in.width - 1));
  const VI y0 = hn::Max(hn::ShiftRight<8>(hn::Add(min_y, round_up)), zero_i);
  const VI y1 = hn::Min(hn::ShiftRight<8>(max_y), hn::Set(di, in.height - 1));
  const auto empty = hn::Or(hn::Gt(x0, x1), hn::Gt(y0, y1));
  hn::Store(hn::IfThenElse(large, hn::Set(di, 2), hn::IfThenZeroElse(empty, hn::Set(di, 1))), di, g.code);
  hn::Store(x0, di, g.x0), hn::Store(x1, di, g.x1), hn::Store(y0, di, g.y0), hn::Store(y1, di, g.y1);
  // Edge functions E_k = (b - a) x (p - a) for edge a -> b, > 0 inside; a
  // sample on an edge belongs to it when it is a left edge (going down) or a
  // bottom edge (going right): the others test E - 1 >= 0.
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    const VI dx = hn::Sub(X[b], X[a]), dy = hn::Sub(Y[b], Y[a]);
    const auto owns_edge = hn::Or(hn::Lt(dy, zero_i), hn::And(hn::Eq(dy, zero_i), hn::Gt(dx, zero_i)));
    hn::Store(hn::Mul(dy, hn::Set(di, -256)), di, g.ea[k]);
    hn::Store(hn::ShiftLeft<8>(dx), di, g.eb[k]);
    const VI c = hn::Sub(hn::Mul(dy, X[a]), hn::Mul(dx, Y[a]));
    hn::Store(hn::Sub(c, hn::IfThenZeroElse(owns_edge, hn::Set(di, 1))), di, g.ec[k]);
  }
  // Barycentric and depth planes over pixel indices, relative to vertex 0.
  const V sub = hn::Set(df, 1.0f / 256.0f);
  const V fx0 = hn::Mul(hn::ConvertTo(df, hn::Add(X[0], ox)), sub);
  const V fy0 = hn::Mul(hn::ConvertTo(df, hn::Add(Y[0], oy)), sub);
  const V dx1 = hn::Mul(hn::ConvertTo(df, hn::Sub(X[1], X[0])), sub), dy1 = hn::Mul(hn::ConvertTo(df, hn::Sub(Y[1], Y[0])), sub);
  const V dx2 = hn::Mul(hn::ConvertTo(df, hn::Sub(X[2], X[0])), sub), dy2 = hn::Mul(hn::ConvertTo(df, hn::Sub(Y[2], Y[0])), sub);
  const V inv_area = hn::Div(hn::Set(df, 1.0f), hn::Sub(hn::Mul(dx1, dy2), hn::Mul(dx2, dy1)));
  const PlaneCoefficients p{hn::Mul(dy2, inv_area), hn::Mul(hn::Neg(dx2), inv_area), hn::Mul(hn::Neg(dy1), inv_area),
                            hn::Mul(dx1, inv_area)};
  hn::Store(fx0, df, g.fx0), hn::Store(fy0, df, g.fy0);
  hn::Store(p.a1, df, g.a1), hn::Store(p.b1, df, g.b1), hn::Store(p.a2, df, g.a2), hn::Store(p.b2, df, g.b2);
  const V dz1 = hn::Sub(Z[1], Z[0]), dz2 = hn::Sub(Z[2], Z[0]);
  const V za = hn::Add(hn::Mul(p.a1, dz1), hn::Mul(p.a2, dz2)), zb = hn::Add(hn::Mul(p.b1, dz1), hn::Mul(p.b2, dz2));
  const V zc = hn::Add(hn::Add(Z[0], hn::Mul(za, hn::Sub(hn::Set(df, float(in.tx0)), fx0))),
                       hn::Mul(zb, hn::Sub(hn::Set(df, float(in.ty0)), fy0)));
  hn::Store(za, df, g.za), hn::Store(zb, df, g.zb), hn::Store(zc, df, g.zc);
  if (in.planes)
    for (int k = 0; k < 3; ++k) hn::Store(W[k], df, g.w[k]);
  // No pixel is nearer than the nearest vertex, less a margin for rounding.
  const V zlow = Clamp01(df, hn::Min(Z[0], hn::Min(Z[1], Z[2])));
  hn::Store(hn::ConvertTo(di, hn::Max(hn::Zero(df), hn::Sub(hn::Mul(zlow, hn::Set(df, formats::depth_scale)), hn::Set(df, 2.0f)))),
            di, g.zmin);
  const RasterColors* colors = in.colors;
  const bool gouraud = colors && colors->varyings;
  const int planes = gouraud ? (colors->secondary ? 6 : 3) : 0;
  if (gouraud) {
    StorePlane(df, p, W[0], W[1], W[2], g.plane[0][0], max_lanes);
    // Each vertex's colors for the triangle's side, divided by w.
    const VI front = hn::And(info, hn::Set(di, 1));
    const VI offset = hn::IfThenZeroElse(hn::Eq(front, hn::Set(di, 1)), hn::Set(di, colors->back));
    VI first[3];
    for (int k = 0; k < 3; ++k) first[k] = hn::Add(hn::Mul(v[k], hn::Set(di, colors->stride)), offset);
    for (int c = 0; c < planes; ++c) {
      V f[3];
      for (int k = 0; k < 3; ++k)
        f[k] = hn::Mul(hn::GatherIndex(df, colors->varyings, hn::Add(first[k], hn::Set(di, c))), W[k]);
      StorePlane(df, p, f[0], f[1], f[2], g.plane[1 + c][0], max_lanes);
    }
  }

  // Small boxes: each sample's coverage, depth and color here, across the
  // group, computed as a stamp would compute them.
  const VI one_i = hn::Set(di, 1), side = hn::Set(di, sample_side);
  const VI wide = hn::Sub(x1, x0), tall = hn::Sub(y1, y0);
  const auto tiny = hn::And(hn::Eq(hn::Load(di, g.code), one_i), hn::And(hn::Lt(wide, side), hn::Lt(tall, side)));
  if (hn::AllFalse(di, tiny)) return;
  // The samples some lane needs: columns and rows up to the widest and tallest box.
  const int columns = 1 + hn::GetLane(hn::MaxOfLanes(di, hn::IfThenElseZero(tiny, wide)));
  const int rows = 1 + hn::GetLane(hn::MaxOfLanes(di, hn::IfThenElseZero(tiny, tall)));
  const StampShape stamp = Stamp();
  const V zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  VI cover = hn::Zero(di);
  for (int s = 0; s < sample_side * sample_side; ++s) {
    if (s % sample_side >= columns || s / sample_side >= rows) continue;
    const VI x = hn::Add(x0, hn::Set(di, s % sample_side)), y = hn::Add(y0, hn::Set(di, s / sample_side));
    VI e[3];
    for (int k = 0; k < 3; ++k)
      e[k] = hn::Add(hn::Add(hn::Load(di, g.ec[k]), hn::Mul(hn::Load(di, g.ea[k]), x)),
                     hn::Mul(hn::Load(di, g.eb[k]), y));
    const auto inside = hn::And(hn::And(hn::Not(hn::Gt(x, x1)), hn::Not(hn::Gt(y, y1))),
                                hn::Gt(hn::Or(hn::Or(e[0], e[1]), e[2]), hn::Set(di, -1)));
    cover = hn::Or(cover, hn::IfThenElseZero(inside, hn::Set(di, 1 << s)));
    // The stamp's origin and the sample's place in it.
    const VI sx = hn::And(x, hn::Set(di, ~(stamp.width - 1))), sy = hn::And(y, hn::Set(di, ~(stamp.rows - 1)));
    const V lx = hn::ConvertTo(df, hn::Sub(x, sx)), ly = hn::ConvertTo(df, hn::Sub(y, sy));
    const V z_origin = hn::Add(hn::Add(zc, hn::Mul(za, hn::ConvertTo(df, sx))), hn::Mul(zb, hn::ConvertTo(df, sy)));
    const V z = hn::Add(z_origin, hn::Add(hn::Mul(lx, za), hn::Mul(ly, zb)));
    const V depth = hn::MulAdd(hn::Min(hn::Max(z, zero), one), hn::Set(df, formats::depth_scale), hn::Set(df, 0.5f));
    hn::Store(hn::ConvertTo(di, depth), di, g.sample_depth[s]);
    if (!gouraud) continue;
    const V pi = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.tx0), x)), fx0);
    const V pj = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.ty0), y)), fy0);
    const auto at = [&](int c) {
      return hn::Add(hn::Add(hn::Load(df, g.plane[c][0]), hn::Mul(hn::Load(df, g.plane[c][1]), pi)),
                     hn::Mul(hn::Load(df, g.plane[c][2]), pj));
    };
    const V inv = hn::Div(one, at(0));
    VI rgb = hn::Zero(di);
    for (int c = 0; c < 3; ++c) {
      V color = hn::Mul(at(1 + c), inv);
      if (planes == 6) color = hn::Add(color, hn::Mul(at(4 + c), inv));
      rgb = hn::Or(rgb, hn::ShiftLeftSame(ToByte(df, color), 8 * c));
    }
    hn::Store(rgb, di, g.sample_color[s]);
  }
  hn::Store(cover, di, g.cover);
  hn::Store(hn::IfThenElse(tiny, hn::Set(di, 3), hn::Load(di, g.code)), di, g.code);
}

// Draws lane `l` of a group whose box is at most sample_side samples a side;
// returns whether a pixel passed the depth test.
HWY_INLINE bool DrawSamples(const RasterInput& in, const RasterTarget& out, const RasterGroup& g, std::size_t l,
                            std::uint32_t value) {
  const bool gouraud = in.colors && in.colors->varyings;
  bool any = false;
  for (auto bits = static_cast<std::uint32_t>(g.cover[l]); bits; bits &= bits - 1) {
    const int s = std::countr_zero(bits);
    const int p = tile_index(g.x0[l] + s % sample_side, g.y0[l] + s / sample_side);
    const auto depth = static_cast<std::uint32_t>(g.sample_depth[s][l]);
    if (depth < out.depth[p]) {  // GL_LESS
      out.depth[p] = depth;
      out.ids[p] = gouraud ? static_cast<std::uint32_t>(g.sample_color[s][l]) : value;
      any = true;
    }
  }
  return any;
}

// The planes of lane l, a triangle that drew, to out (see RasterInput::planes).
HWY_INLINE void WritePlanes(const RasterInput& in, const RasterGroup& g, const BinnedTriangle& t, std::size_t l,
                            float* out) {
  const RasterDrawn d{0, g.fx0[l], g.fy0[l], g.a1[l], g.b1[l], g.a2[l], g.b2[l]};
  const float oow[3] = {g.w[0][l], g.w[1][l], g.w[2][l]};
  const float* v[3] = {in.varyings, in.varyings, in.varyings};
  if (in.stride)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = t.v[k];
      v[k] += static_cast<std::size_t>(i < in.vertex_count ? i : i - in.vertex_count + in.clip_base) *
              static_cast<std::size_t>(in.stride);
    }
  triangle_planes(d, oow, v, in.stride, out);
}

// Rasterizes lane `l` of a group by stamps of up to 4 x 4 pixels (one block
// of the tile); returns whether a pixel passed the depth test.
HWY_INLINE bool StampTriangle(const RasterInput& in, const RasterTarget& out, const RasterGroup& g, std::size_t l,
                              std::uint32_t id) {
  const StampTag di;
  const hn::Rebind<float, decltype(di)> df;
  using VI = hn::Vec<decltype(di)>;
  using VF = hn::Vec<decltype(df)>;
  const int lanes = static_cast<int>(hn::Lanes(di));
  const StampShape stamp = Stamp();
  const int sw = stamp.width, rows = stamp.rows;
  const auto [lx, ly] = LanesOf(stamp);
  VI off[3];
  for (int k = 0; k < 3; ++k)
    off[k] = hn::Add(hn::Mul(lx, hn::Set(di, g.ea[k][l])), hn::Mul(ly, hn::Set(di, g.eb[k][l])));
  const VF flx = hn::ConvertTo(df, lx), fly = hn::ConvertTo(df, ly);
  const VF za = hn::Set(df, g.za[l]), zb = hn::Set(df, g.zb[l]);
  const VF zoff = hn::Add(hn::Mul(flx, za), hn::Mul(fly, zb));
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), scale = hn::Set(df, formats::depth_scale), half = hn::Set(df, 0.5f);
  const auto zmin = static_cast<std::uint32_t>(g.zmin[l]);
  {
    // Hidden already where every block of the box is nearer than the
    // triangle can be: then none of the work below.
    bool open = false;
    for (int by = g.y0[l] >> 2; by <= g.y1[l] >> 2 && !open; ++by)
      for (int bx = g.x0[l] >> 2; bx <= g.x1[l] >> 2 && !open; ++bx) open = out.block_max[by * 16 + bx] > zmin;
    if (!open) return false;
  }
  const RasterColors* colors = in.colors;
  const bool gouraud = colors && colors->varyings;
  const int planes = gouraud ? (colors->secondary ? 7 : 4) : 0;
  VF plane[7][3];
  for (int c = 0; c < planes; ++c)
    for (int k = 0; k < 3; ++k) plane[c][k] = hn::Set(df, g.plane[c][k][l]);
  const VI value = hn::Set(di, static_cast<std::int32_t>(colors && !gouraud ? g.flat[l] : id));
  bool any = false;
  // Edge functions at the stamps' pixels, stepped from stamp to stamp (exact: integers).
  const int x_first = g.x0[l] & ~(sw - 1);
  VI row[3], step_x[3], step_y[3];
  for (int k = 0; k < 3; ++k) {
    const int y_first = g.y0[l] & ~(rows - 1);
    row[k] = hn::Add(hn::Set(di, g.ec[k][l] + g.ea[k][l] * x_first + g.eb[k][l] * y_first), off[k]);
    step_x[k] = hn::Set(di, g.ea[k][l] * sw), step_y[k] = hn::Set(di, g.eb[k][l] * rows);
  }
  for (int y = g.y0[l] & ~(rows - 1); y <= g.y1[l]; y += rows) {
    VI e[3] = {row[0], row[1], row[2]};
    for (int k = 0; k < 3; ++k) row[k] = hn::Add(row[k], step_y[k]);
    for (int x = x_first; x <= g.x1[l]; x += sw) {
      const VI e0 = e[0], e1 = e[1], e2 = e[2];
      for (int k = 0; k < 3; ++k) e[k] = hn::Add(e[k], step_x[k]);
      const int block = tile_index(x, y & ~3) >> 4;
      // Hidden where the block is nearer throughout: nothing here can pass GL_LESS.
      if (out.block_max[block] <= zmin) continue;
      const auto inside = hn::Gt(hn::Or(hn::Or(e0, e1), e2), hn::Set(di, -1));  // all E >= 0
      if (hn::AllFalse(di, inside)) continue;
      VF z = hn::Add(hn::Set(df, g.zc[l] + g.za[l] * float(x) + g.zb[l] * float(y)), zoff);
      z = hn::Min(hn::Max(z, zero), one);
      // Depths are below 2^24 and compare alike as signed integers.
      const VI d = hn::ConvertTo(di, hn::MulAdd(z, scale, half));
      std::int32_t* dp = reinterpret_cast<std::int32_t*>(out.depth) + tile_index(x, y);
      std::int32_t* ip = reinterpret_cast<std::int32_t*>(out.ids) + tile_index(x, y);
      const VI old = hn::Load(di, dp);
      const auto pass = hn::And(inside, hn::Lt(d, old));  // GL_LESS
      if (hn::AllFalse(di, pass)) continue;
      any = true;
      hn::Store(hn::IfThenElse(pass, d, old), di, dp);
      VI written = value;
      if (gouraud) {
        // Interpolated as the deferred pass would: di, dj from vertex 0, in pixels.
        const VF pi = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.tx0 + x), lx)), hn::Set(df, g.fx0[l]));
        const VF pj = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.ty0 + y), ly)), hn::Set(df, g.fy0[l]));
        const auto at = [&](const VF* f) { return hn::Add(hn::Add(f[0], hn::Mul(f[1], pi)), hn::Mul(f[2], pj)); };
        const VF inv = hn::Div(one, at(plane[0]));
        VI rgb = hn::Zero(di);
        for (int c = 0; c < 3; ++c) {
          VF color = hn::Mul(at(plane[1 + c]), inv);
          if (planes == 7) color = hn::Add(color, hn::Mul(at(plane[4 + c]), inv));
          rgb = hn::Or(rgb, hn::ShiftLeftSame(ToByte(df, color), 8 * c));
        }
        written = rgb;
      }
      hn::Store(hn::IfThenElse(pass, written, hn::Load(di, ip)), di, ip);
      // The block's largest depth: a stamp of 16 holds the whole block.
      out.block_max[block] =
          lanes < 16 ? BlockMax(out.depth, block)
                     : static_cast<std::uint32_t>(hn::GetLane(hn::MaxOfLanes(di, hn::IfThenElse(pass, d, old))));
    }
  }
  return any;
}

// rasterize_large_scalar, a stamp (a 4 x 4 block, or the rows of one that
// fill a vector) at a time: each edge's value at the stamp's first pixel in
// 64 bits decides whether the stamp is inside it, outside, or crossed, and
// only a crossed edge is tested lane by lane: in 32 bits where its steps
// across the stamp fit them, else lane by lane in scalar 64 bits.
bool RasterizeLarge(const LargeTriangle& t, const RasterTarget& out) {
  const StampTag di;
  const hn::Rebind<float, StampTag> df;
  const StampShape stamp = Stamp();
  const int sw = stamp.width, rows = stamp.rows, lanes = sw * rows;
  const auto [lx, ly] = LanesOf(stamp);
  // Each edge's offsets over a stamp, and their least and largest (at its corners).
  StampInt off[3];
  std::int64_t low[3], high[3];
  bool narrow[3];  // the offsets and a crossed stamp's values fit 32 bits
  for (int k = 0; k < 3; ++k) {
    const std::int64_t ea = t.ea[k] < 0 ? -t.ea[k] : t.ea[k], eb = t.eb[k] < 0 ? -t.eb[k] : t.eb[k];
    narrow[k] = 3 * (ea + eb) < (std::int64_t{1} << 30);
    off[k] = narrow[k] ? hn::Add(hn::Mul(lx, hn::Set(di, static_cast<std::int32_t>(t.ea[k]))),
                                 hn::Mul(ly, hn::Set(di, static_cast<std::int32_t>(t.eb[k]))))
                       : hn::Zero(di);
    const std::int64_t across = t.ea[k] * (sw - 1), down = t.eb[k] * (rows - 1);
    low[k] = std::min<std::int64_t>(0, across) + std::min<std::int64_t>(0, down);
    high[k] = std::max<std::int64_t>(0, across) + std::max<std::int64_t>(0, down);
  }
  const StampFloat x0 = hn::Set(df, t.x0), y0 = hn::Set(df, t.y0), z0 = hn::Set(df, t.z0);
  const StampFloat za = hn::Set(df, t.za), zb = hn::Set(df, t.zb);
  const StampFloat zero = hn::Zero(df), one = hn::Set(df, 1.0f), scale = hn::Set(df, formats::depth_scale),
                   half = hn::Set(df, 0.5f);
  const StampInt value = hn::Set(di, static_cast<std::int32_t>(t.value));
  const int u0 = t.i0 - t.tx0, u1 = t.i1 - t.tx0, v0 = t.j0 - t.ty0, v1 = t.j1 - t.ty0;
  // The blocks this triangle drew in, their largest depths set at the end:
  // until then each block's skip reads its largest depth as it was before.
  std::uint64_t drew[raster_tile_size * raster_tile_size / 16 / 64] = {};
  for (int v = v0 & ~(rows - 1); v <= v1; v += rows) {
    const StampInt jl = hn::Add(hn::Set(di, v), ly);
    const auto rows_in = hn::And(hn::Gt(jl, hn::Set(di, v0 - 1)), hn::Lt(jl, hn::Set(di, v1 + 1)));
    const StampFloat fj = hn::ConvertTo(df, hn::Add(jl, hn::Set(di, t.ty0)));
    const StampFloat zrow = hn::Add(z0, hn::Mul(zb, hn::Sub(fj, y0)));
    // Gouraud: each plane's term in dj, the same along the row of stamps
    // (q, then the primary colors, then the secondary).
    StampFloat row_terms[7] = {zero, zero, zero, zero, zero, zero, zero};
    if (t.planes) {
      const StampFloat dJ = hn::Sub(fj, hn::Set(df, t.planes[1]));
      row_terms[0] = hn::Mul(hn::Set(df, t.planes[4]), dJ);
      for (int c = 0; c < (t.secondary ? 6 : 3); ++c)
        row_terms[1 + c] = hn::Mul(hn::Set(df, t.planes[5 + 3 * (t.offset + c) + 2]), dJ);
    }
    for (int u = u0 & ~(sw - 1); u <= u1; u += sw) {
      const int block = tile_index(u, v & ~3) >> 4;
      if (out.block_max[block] <= t.zmin) continue;
      const std::int64_t i = t.tx0 + u, j = t.ty0 + v;
      auto inside = rows_in;
      if (u < u0 || u + sw - 1 > u1) {
        const StampInt il = hn::Add(hn::Set(di, u), lx);
        inside = hn::And(inside, hn::And(hn::Gt(il, hn::Set(di, u0 - 1)), hn::Lt(il, hn::Set(di, u1 + 1))));
      }
      bool outside = false;
      for (int k = 0; k < 3 && !outside; ++k) {
        const std::int64_t e = t.ec[k] + t.ea[k] * i + t.eb[k] * j;
        if (e + low[k] >= 0) continue;  // the whole stamp inside this edge
        outside = e + high[k] < 0;
        if (narrow[k]) {  // crossed: here |e| is below 2^30, and so is each sum
          inside = hn::And(inside, hn::Gt(hn::Add(hn::Set(di, static_cast<std::int32_t>(e)), off[k]), hn::Set(di, -1)));
          continue;
        }
        std::uint64_t bits = 0;
        for (int l = 0; l < lanes; ++l)
          bits |= std::uint64_t{e + t.ea[k] * (l & (sw - 1)) + t.eb[k] * (l >> stamp.width_shift) >= 0} << l;
        std::uint8_t bytes[8];
        std::memcpy(bytes, &bits, sizeof bytes);
        inside = hn::And(inside, hn::LoadMaskBits(di, bytes));
      }
      if (outside || hn::AllFalse(di, inside)) continue;
      const StampFloat fi = hn::ConvertTo(df, hn::Add(hn::Set(di, t.tx0 + u), lx));
      const StampFloat z = hn::Add(zrow, hn::Mul(za, hn::Sub(fi, x0)));
      const StampInt d = hn::ConvertTo(di, hn::Add(hn::Mul(hn::Min(hn::Max(z, zero), one), scale), half));
      // Depths are below 2^24 and compare alike as signed integers.
      std::int32_t* dp = reinterpret_cast<std::int32_t*>(out.depth) + tile_index(u, v);
      std::int32_t* ip = reinterpret_cast<std::int32_t*>(out.ids) + tile_index(u, v);
      const StampInt old = hn::Load(di, dp);
      const auto pass = hn::And(inside, hn::Lt(d, old));  // GL_LESS
      if (hn::AllFalse(di, pass)) continue;
      hn::Store(hn::IfThenElse(pass, d, old), di, dp);
      StampInt written = value;
      if (t.planes) {
        const StampFloat dI = hn::Sub(fi, hn::Set(df, t.planes[0]));
        const auto at = [&](const float* p, StampFloat dj_term) {
          return hn::Add(hn::Add(hn::Set(df, p[0]), hn::Mul(hn::Set(df, p[1]), dI)), dj_term);
        };
        const StampFloat inv = hn::Div(one, at(t.planes + 2, row_terms[0]));
        StampInt rgb = hn::Zero(di);
        for (int c = 0; c < 3; ++c) {
          const float* pa = t.planes + 5 + 3 * (t.offset + c);
          StampFloat color = hn::Mul(at(pa, row_terms[1 + c]), inv);
          if (t.secondary) color = hn::Add(color, hn::Mul(at(pa + 9, row_terms[4 + c]), inv));
          rgb = hn::Or(rgb, hn::ShiftLeftSame(ToByte(df, color), 8 * c));
        }
        written = rgb;
      }
      hn::Store(hn::IfThenElse(pass, written, hn::Load(di, ip)), di, ip);
      drew[block >> 6] |= std::uint64_t{1} << (block & 63);
    }
  }
  bool any = false;
  for (int word = 0; word < int(std::size(drew)); ++word)
    for (std::uint64_t bits = drew[word]; bits; bits &= bits - 1) {
      any = true;
      const int b = 64 * word + std::countr_zero(bits);
      out.block_max[b] = BlockMax(out.depth, b);
    }
  return any;
}

// write_tile_colors_scalar, four pixels (one row of a 4 x 4 block) at a
// time: their bytes packed to 12 in a 16-byte store, the next store
// overwriting the 4 past them; near a row's end, through a buffer.
void WriteTileColors(const std::uint32_t* colors, const std::uint32_t* depth, std::uint32_t cleared,
                     std::uint32_t background, int w, int h, std::uint8_t* rows, std::ptrdiff_t row_step) {
#if HWY_TARGET == HWY_SCALAR
  write_tile_colors_scalar(colors, depth, cleared, background, w, h, rows, row_step);
#else
  const hn::Full128<std::uint32_t> du;
  const hn::Full128<std::uint8_t> d8;
  const auto bg = hn::Set(du, background), empty = hn::Set(du, cleared);
  alignas(16) static constexpr std::uint8_t pack[16] = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 15, 15, 15, 15};
  const auto table = hn::Load(d8, pack);
  for (int j = 0; j < h; ++j) {
    std::uint8_t* out = rows + j * row_step;
    for (int i = 0; i < w; i += 4) {
      const int p = tile_index(i, j);
      const auto rgb = hn::IfThenElse(hn::Eq(hn::Load(du, depth + p), empty), bg, hn::Load(du, colors + p));
      const auto bytes = hn::TableLookupBytes(hn::BitCast(d8, rgb), table);
      if (3 * i + 16 <= 3 * w) {
        hn::StoreU(bytes, d8, out + 3 * i);
      } else {
        alignas(16) std::uint8_t last[16];
        hn::Store(bytes, d8, last);
        std::memcpy(out + 3 * i, last, 3 * static_cast<std::size_t>(std::min(4, w - i)));
      }
    }
  }
#endif
}

std::size_t RasterizeTriangles(const RasterInput& in, const RasterTarget& out, std::size_t begin, std::size_t end,
                               std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count) {
  const D df;
  const std::size_t lanes = hn::Lanes(df);
  drawn_count = 0;
  RasterGroup g;
  HWY_ALIGN BinnedTriangle tail[max_lanes];
  const RasterColors* colors = in.colors;
  for (std::size_t first = begin; first < end; first += lanes) {
    const std::size_t m = std::min(lanes, end - first);
    const BinnedTriangle* tris = in.triangles + first;
    if (m < lanes) {  // the last group: padded with copies of its last triangle
      std::copy_n(tris, m, tail);
      std::fill(tail + m, tail + lanes, tris[m - 1]);
      tris = tail;
    }
    // The vertices are scattered: fetch the next group's while this one draws.
    for (std::size_t k = first + lanes; k < std::min(end, first + 2 * lanes); ++k)
      for (const std::uint32_t v : in.triangles[k].v) {
        const std::size_t vertex = v < in.vertex_count ? v : v - in.vertex_count + in.clip_base;
        hwy::Prefetch(in.screen + 4 * vertex);
        if (colors && colors->varyings) hwy::Prefetch(colors->varyings + vertex * colors->stride);
        if (in.varyings) hwy::Prefetch(in.varyings + vertex * in.stride);
      }
    SetupGroup(in, tris, g);
    for (std::size_t l = 0; l < m; ++l) {
      if (g.code[l] == 0) continue;
      if (g.code[l] == 2) return first + l;
      if (colors && !colors->varyings) {
        const BinnedTriangle& t = tris[l];
        const bool back = colors->two_sided && !t.front();
        const float* f = colors->faces + std::size_t{t.source()} * (colors->two_sided ? 6 : 3) + (back ? 3 : 0);
        std::uint32_t rgb = 0;
        for (int c = 0; c < 3; ++c) {
          const float clamped = f[c] > 0.0f ? (f[c] < 1.0f ? f[c] : 1.0f) : 0.0f;
          rgb |= static_cast<std::uint32_t>(static_cast<int>(clamped * 255.0f + 0.5f)) << (8 * c);
        }
        g.flat[l] = rgb;
      }
      const auto id = first_id + static_cast<std::uint32_t>(drawn_count);
      if (g.code[l] == 3 ? !DrawSamples(in, out, g, l, colors && !colors->varyings ? g.flat[l] : id)
                         : !StampTriangle(in, out, g, l, id))
        continue;
      if (in.planes) WritePlanes(in, g, tris[l], l, in.planes + std::size_t{id} * (5 + 3 * std::size_t(in.stride)));
      drawn[drawn_count++] = {static_cast<std::uint32_t>(first + l), g.fx0[l], g.fy0[l], g.a1[l], g.b1[l], g.a2[l], g.b2[l]};
    }
  }
  return end;
}

// x = m * (px, py, pz, 1) in glm's order: (m0 x + m1 y) + (m2 z + m3 w).
HWY_INLINE void Transform4(D d, const float* m, V x, V y, V z, V w, V out[4]) {
  for (int r = 0; r < 4; ++r) {
    const V a = hn::Add(hn::Mul(hn::Set(d, m[r]), x), hn::Mul(hn::Set(d, m[4 + r]), y));
    const V b = hn::Add(hn::Mul(hn::Set(d, m[8 + r]), z), hn::Mul(hn::Set(d, m[12 + r]), w));
    out[r] = hn::Add(a, b);
  }
}

void TransformVertices(const VertexInput& in, const VertexOutput& out) {
  const D d;
  const hn::RebindToSigned<D> di;
  const hn::Rebind<std::uint8_t, decltype(di)> du8;
  using VI = hn::Vec<decltype(di)>;
  const std::size_t lanes = hn::Lanes(d);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f), guard = hn::Set(d, in.guard);
  const V w2 = hn::Set(d, static_cast<float>(in.width) * 0.5f), h2 = hn::Set(d, static_cast<float>(in.height) * 0.5f);
  const V subpixel = hn::Set(d, 256.0f);
  HWY_ALIGN float buf[6][max_lanes];  // the last, partial vector
  HWY_ALIGN float soa[6][max_lanes];
  for (std::size_t first = 0; first < in.n; first += lanes) {
    const std::size_t m = std::min(lanes, in.n - first);
    V P[3], N[3] = {zero, zero, zero};
    if (m == lanes) {
      hn::LoadInterleaved3(d, in.positions + 3 * first, P[0], P[1], P[2]);
      if (in.normals) hn::LoadInterleaved3(d, in.normals + 3 * first, N[0], N[1], N[2]);
    } else {
      for (int c = 0; c < 6; ++c) std::fill_n(buf[c], lanes, 0.0f);
      for (std::size_t i = 0; i < m; ++i)
        for (int c = 0; c < 3; ++c) {
          buf[c][i] = in.positions[3 * (first + i) + c];
          if (in.normals) buf[3 + c][i] = in.normals[3 * (first + i) + c];
        }
      for (int c = 0; c < 3; ++c) P[c] = hn::Load(d, buf[c]), N[c] = hn::Load(d, buf[3 + c]);
    }
    V eye[4], clip[4];
    Transform4(d, in.eye_from_object, P[0], P[1], P[2], one, eye);
    Transform4(d, in.clip_from_eye, eye[0], eye[1], eye[2], eye[3], clip);
    // Outside where a plane's distance is not >= 0 (NaN too).
    const V distance[6] = {hn::Add(clip[3], clip[2]),
                           hn::Sub(clip[3], clip[2]),
                           hn::Add(hn::Mul(guard, clip[3]), clip[0]),
                           hn::Sub(hn::Mul(guard, clip[3]), clip[0]),
                           hn::Add(hn::Mul(guard, clip[3]), clip[1]),
                           hn::Sub(hn::Mul(guard, clip[3]), clip[1])};
    VI code = hn::Zero(di);
    for (int p = 0; p < 6; ++p)
      code = hn::Or(code, hn::IfThenZeroElse(hn::RebindMask(di, hn::Ge(distance[p], zero)), hn::Set(di, 1 << p)));
    // The viewport transform and snapping, where inside.
    const V oow = hn::Div(one, clip[3]);
    const V wx = hn::Add(hn::Mul(hn::Mul(clip[0], oow), w2), w2);
    const V wy = hn::Add(hn::Mul(hn::Mul(clip[1], oow), h2), h2);
    const V wz = hn::Add(hn::Mul(hn::Mul(clip[2], oow), half), half);
    const auto outside = hn::Ne(code, hn::Zero(di));
    const VI marker = hn::Set(di, INT32_MIN);
    const VI sx = hn::IfThenElse(outside, marker, hn::NearestInt(hn::Mul(hn::Sub(wx, half), subpixel)));
    const VI sy = hn::IfThenElse(outside, marker, hn::NearestInt(hn::Mul(hn::Sub(wy, half), subpixel)));
    const VI sz = hn::IfThenZeroElse(outside, hn::BitCast(di, wz));
    const VI sw = hn::IfThenZeroElse(outside, hn::BitCast(di, oow));
    const VI codes = code;
    if (m == lanes) {
      hn::StoreInterleaved4(sx, sy, sz, sw, di, out.screen + 4 * first);
      hn::StoreU(hn::DemoteTo(du8, codes), du8, out.outcodes + first);
    } else {
      HWY_ALIGN std::int32_t words[4][max_lanes];
      hn::Store(sx, di, words[0]), hn::Store(sy, di, words[1]), hn::Store(sz, di, words[2]), hn::Store(sw, di, words[3]);
      HWY_ALIGN std::int32_t c[max_lanes];
      hn::Store(codes, di, c);
      for (std::size_t i = 0; i < m; ++i) {
        for (int k = 0; k < 4; ++k) out.screen[4 * (first + i) + k] = words[k][i];
        out.outcodes[first + i] = static_cast<std::uint8_t>(c[i]);
      }
    }
    if (!in.normals) continue;
    // n = normal_matrix * N, then GL_NORMALIZE: n / |n| where |n| > 0.
    const float* nm = in.normal_matrix;
    V n[3];
    for (int r = 0; r < 3; ++r)
      n[r] = hn::Add(hn::Add(hn::Mul(hn::Set(d, nm[r]), N[0]), hn::Mul(hn::Set(d, nm[3 + r]), N[1])),
                     hn::Mul(hn::Set(d, nm[6 + r]), N[2]));
    const V len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(n[0], n[0]), hn::Mul(n[1], n[1])), hn::Mul(n[2], n[2])));
    const auto positive = hn::Gt(len, zero);
    const V safe = hn::IfThenElse(positive, len, one);
    for (int r = 0; r < 3; ++r) n[r] = hn::IfThenElse(positive, hn::Div(n[r], safe), n[r]);
    const V values[6] = {eye[0], eye[1], eye[2], n[0], n[1], n[2]};
    float* planes[6] = {out.px, out.py, out.pz, out.nx, out.ny, out.nz};
    if (planes[0]) {
      for (int c = 0; c < 6; ++c) {
        if (m == lanes) {
          hn::StoreU(values[c], d, planes[c] + first);
        } else {
          hn::Store(values[c], d, soa[c]);
          std::copy_n(soa[c], m, planes[c] + first);
        }
      }
    }
    if (out.eye_and_normal) {
      for (int c = 0; c < 6; ++c) hn::Store(values[c], d, soa[c]);
      float* o = out.eye_and_normal + 6 * first;
      for (std::size_t i = 0; i < m; ++i, o += 6)
        for (int c = 0; c < 6; ++c) o[c] = soa[c][i];
    }
  }
}

// Triangle setup, a vector of triangles at once, in double: snapped
// coordinates below 2^24 make every product and difference below exact.
std::size_t SetupTriangles(const SetupInput& in, std::size_t n, const SetupOutput& out) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int32_t, decltype(dd)> di;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  const std::size_t lanes = hn::Lanes(dd);
  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0), subpixel = hn::Set(dd, 256.0);
  const VD inv_subpixel = hn::Set(dd, 1.0 / 256.0), limit = hn::Set(dd, 16777216.0);
  const VD last_i = hn::Set(dd, in.width - 1.0), last_j = hn::Set(dd, in.height - 1.0);
  const VI base = hn::Set(di, static_cast<std::int32_t>(in.base));
  const hn::RebindToSigned<decltype(dd)> dl;
  const VI zero_i = hn::Zero(di), one_i = hn::Set(di, 1), two_i = hn::Set(di, 2), three_i = hn::Set(di, 3);
  // Indices are read as signed: those of 2^31 and more are negative.
  const VI last_vertex = hn::Set(di, static_cast<std::int32_t>(in.vertices) - 1);
  const auto* screen_xy = reinterpret_cast<const std::int64_t*>(in.screen);
  const auto* indices = reinterpret_cast<const std::int32_t*>(in.indices);
  auto* records = reinterpret_cast<std::int32_t*>(out.triangles);
  std::size_t kept = 0, t = 0;
  for (; t + lanes <= n; t += lanes) {
    // Vertices are scattered: fetch those of a few vectors ahead.
    constexpr std::size_t ahead = 16;
    for (std::size_t k = 3 * (t + ahead); k < 3 * std::min(n, t + ahead + lanes); ++k)
      hwy::Prefetch(in.screen + 4 * (std::size_t{in.base} + in.indices[k]));
    VI v[3];
    hn::LoadInterleaved3(di, indices + 3 * t, v[0], v[1], v[2]);
    const auto past = hn::Or(hn::Or(hn::Lt(v[0], zero_i), hn::Gt(v[0], last_vertex)),
                             hn::Or(hn::Or(hn::Lt(v[1], zero_i), hn::Gt(v[1], last_vertex)),
                                    hn::Or(hn::Lt(v[2], zero_i), hn::Gt(v[2], last_vertex))));
    if (!hn::AllFalse(di, past)) {
      *out.past = t + static_cast<std::size_t>(hn::FindFirstTrue(di, past));
      return kept;
    }
    VD x[3], y[3];
    VD big = zero;
    for (int k = 0; k < 3; ++k) {
      v[k] = hn::Add(v[k], base);
      // x and y in one 64-bit lane: y << 32 | x.
      const auto xy = hn::GatherIndex(dl, screen_xy, hn::ShiftLeft<1>(hn::PromoteTo(dl, v[k])));
      x[k] = hn::ConvertTo(dd, hn::ShiftRight<32>(hn::ShiftLeft<32>(xy)));
      y[k] = hn::ConvertTo(dd, hn::ShiftRight<32>(xy));
      big = hn::Max(big, hn::Max(hn::Abs(x[k]), hn::Abs(y[k])));
    }
    // Also false for the outside marker. Where x and y are below 2^24, z is a
    // number: a NaN depth from the vertex stage comes with a NaN (marker-like) x.
    const auto fast = hn::Lt(big, limit);
    const VD area = hn::Sub(hn::Mul(hn::Sub(x[1], x[0]), hn::Sub(y[2], y[0])),
                            hn::Mul(hn::Sub(x[2], x[0]), hn::Sub(y[1], y[0])));
    const VD i_lo = hn::Max(hn::Ceil(hn::Mul(hn::Min(x[0], hn::Min(x[1], x[2])), inv_subpixel)), zero);
    const VD i_hi = hn::Min(hn::Floor(hn::Mul(hn::Max(x[0], hn::Max(x[1], x[2])), inv_subpixel)), last_i);
    const VD j_lo = hn::Max(hn::Ceil(hn::Mul(hn::Min(y[0], hn::Min(y[1], y[2])), inv_subpixel)), zero);
    const VD j_hi = hn::Min(hn::Floor(hn::Mul(hn::Max(y[0], hn::Max(y[1], y[2])), inv_subpixel)), last_j);
    auto drawn = hn::And(hn::Ne(area, zero), hn::And(hn::Le(i_lo, i_hi), hn::Le(j_lo, j_hi)));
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
    // 0 culled, 1 front, 2 back, 3 undecided.
    VD code_d = hn::IfThenElseZero(drawn, hn::IfThenElse(hn::Gt(area, zero), one, hn::Set(dd, 2.0)));
    code_d = hn::IfThenElse(fast, code_d, hn::Set(dd, 3.0));
    const VI code = hn::DemoteTo(di, code_d);
    const auto keep = hn::Ne(code, zero_i);
    if (hn::AllFalse(di, keep)) continue;
    const auto back = hn::Eq(code, two_i), open = hn::Eq(code, three_i);
    // The record: counter-clockwise vertices, and info.
    const VI offset = hn::Iota(di, static_cast<std::int32_t>(t));
    const VI info = hn::Or(hn::Add(hn::Set(di, static_cast<std::int32_t>(in.first_info)),
                                   hn::Mul(offset, hn::Set(di, static_cast<std::int32_t>(in.info_step)))),
                           hn::IfThenElseZero(hn::Eq(code, one_i), one_i));
    const VI v1 = hn::IfThenElse(back, v[2], v[1]), v2 = hn::IfThenElse(back, v[1], v[2]);
    const VI lo_i = hn::DemoteTo(di, i_lo), hi_i = hn::DemoteTo(di, i_hi);
    const VI lo_j = hn::DemoteTo(di, j_lo), hi_j = hn::DemoteTo(di, j_hi);
    const VI tx = hn::ShiftRight<raster_tile_shift>(lo_i), ty = hn::ShiftRight<raster_tile_shift>(lo_j);
    const auto one_tile = hn::And(hn::Eq(tx, hn::ShiftRight<raster_tile_shift>(hi_i)),
                                  hn::Eq(ty, hn::ShiftRight<raster_tile_shift>(hi_j)));
    VI tile = hn::IfThenElse(one_tile, hn::Add(hn::Mul(ty, hn::Set(di, in.tiles_x)), tx), hn::Set(di, several_tiles));
    tile = hn::IfThenElse(open, hn::Set(di, undecided), tile);
    hn::StoreInterleaved4(hn::Compress(v[0], keep), hn::Compress(v1, keep), hn::Compress(v2, keep),
                          hn::Compress(hn::IfThenElse(open, offset, info), keep), di, records + 4 * kept);
    hn::StoreU(hn::Compress(tile, keep), di, out.tile + kept);
    hn::StoreU(hn::Compress(lo_i, keep), di, out.i_lo + kept);
    hn::StoreU(hn::Compress(hi_i, keep), di, out.i_hi + kept);
    hn::StoreU(hn::Compress(lo_j, keep), di, out.j_lo + kept);
    hn::StoreU(hn::Compress(hi_j, keep), di, out.j_hi + kept);
    kept += hn::CountTrue(di, keep);
  }
  for (; t < n; ++t, ++kept) {  // the rest, to the scalar path
    if (std::max({in.indices[3 * t], in.indices[3 * t + 1], in.indices[3 * t + 2]}) >= in.vertices) {
      *out.past = t;
      return kept;
    }
    BinnedTriangle& r = out.triangles[kept];
    for (int k = 0; k < 3; ++k) r.v[k] = in.base + in.indices[3 * t + k];
    r.info = static_cast<std::uint32_t>(t);
    out.tile[kept] = undecided;
  }
  return kept;
}

std::size_t InterpolateTile(const InterpolateInput& in, float* const out[], std::int32_t* pixels) {
  // A 4 x 4 block is 16 consecutive pixels: lane l at (l % 4, l / 4).
  const hn::CappedTag<float, 16> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VF = hn::Vec<decltype(df)>;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const auto cleared = hn::Set(di, static_cast<std::int32_t>(formats::cleared_depth));
  const VF one = hn::Set(df, 1.0f);
  const auto* ids = reinterpret_cast<const std::int32_t*>(in.ids);
  std::size_t n = 0;
  for (int block = 0; block < raster_tile_size * raster_tile_size / 16; ++block) {
    const int bx = (block % (raster_tile_size / 4)) * 4, by = (block / (raster_tile_size / 4)) * 4;
    for (int l0 = 0; l0 < 16; l0 += lanes) {
      const int p = block * 16 + l0;
      const auto depth = hn::LoadU(di, reinterpret_cast<const std::int32_t*>(in.depth) + p);
      const auto covered = hn::Lt(depth, cleared);
      if (hn::AllFalse(di, covered)) continue;
      const auto lane = hn::Iota(di, l0);
      const VF fi = hn::ConvertTo(df, hn::Add(hn::Set(di, in.tx0 + bx), hn::And(lane, hn::Set(di, 3))));
      const VF fj = hn::ConvertTo(df, hn::Add(hn::Set(di, in.ty0 + by), hn::ShiftRight<2>(lane)));
      const auto id = hn::LoadU(di, ids + p);
      // A few triangles share the vector's pixels: each one's planes,
      // broadcast, for its lanes. Candidates are the covered lanes that start
      // a run of one triangle along a row; a run of a triangle already done is
      // skipped. (No mask feeds the next triangle's address: the loop runs ahead.)
      auto starts = covered;
      if (p > 0) {
        const auto before = hn::Lt(hn::LoadU(di, reinterpret_cast<const std::int32_t*>(in.depth) + p - 1), cleared);
        // Within the row and the vector: a vector narrower than a row starts its own runs.
        const auto inner = hn::And(hn::Ne(hn::And(lane, hn::Set(di, 3)), hn::Zero(di)), hn::Gt(lane, hn::Set(di, l0)));
        const auto same = hn::And(hn::And(before, hn::Eq(id, hn::LoadU(di, ids + p - 1))), inner);
        starts = hn::AndNot(same, covered);
      }
      std::uint8_t bytes[8] = {};
      hn::StoreMaskBits(di, starts, bytes);
      // Per lane, its triangle's planes at the pixel: q, then each attribute / w.
      VF q = one, value[interpolated];
      for (VF& v : value) v = hn::Zero(df);
      std::uint32_t done = 0;
      for (std::uint32_t bits = bytes[0] | std::uint32_t{bytes[1]} << 8; bits; bits &= bits - 1) {
        const int k = std::countr_zero(bits);
        if (done >> k & 1u) continue;
        const std::int32_t t = ids[p + k];
        const auto mine = hn::And(covered, hn::Eq(id, hn::Set(di, t)));
        std::uint8_t mine_bytes[8] = {};
        hn::StoreMaskBits(di, mine, mine_bytes);
        done |= mine_bytes[0] | std::uint32_t{mine_bytes[1]} << 8;
        const float* r = in.triangles + static_cast<std::size_t>(t) * in.stride;
        const VF dI = hn::Sub(fi, hn::Set(df, r[0])), dJ = hn::Sub(fj, hn::Set(df, r[1]));
        const auto plane = [&](int o) {
          return hn::Add(hn::Add(hn::Set(df, r[o]), hn::Mul(hn::Set(df, r[o + 1]), dI)),
                         hn::Mul(hn::Set(df, r[o + 2]), dJ));
        };
        const auto mine_f = hn::RebindMask(df, mine);
        q = hn::IfThenElse(mine_f, plane(2), q);
        for (int a = 0; a < interpolated; ++a) value[a] = hn::IfThenElse(mine_f, plane(5 + 3 * a), value[a]);
      }
      const VF inv = hn::Div(one, q);
      const auto covered_f = hn::RebindMask(df, covered);
      for (int a = 0; a < interpolated; ++a) hn::CompressStore(hn::Mul(value[a], inv), covered_f, df, out[a] + n);
      n += hn::CompressStore(hn::Add(hn::Set(di, p), hn::Iota(di, 0)), covered, di, pixels + n);
    }
  }
  return n;
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(ShadePoints);
HWY_EXPORT(RasterizeTriangles);
HWY_EXPORT(SetupTriangles);
HWY_EXPORT(TransformVertices);
HWY_EXPORT(InterpolateTile);
HWY_EXPORT(RasterizeLarge);
HWY_EXPORT(WriteTileColors);

void write_tile_colors(const std::uint32_t* colors, const std::uint32_t* depth, std::uint32_t cleared,
                       std::uint32_t background, int w, int h, std::uint8_t* rows, std::ptrdiff_t row_step) {
  HWY_DYNAMIC_DISPATCH(WriteTileColors)(colors, depth, cleared, background, w, h, rows, row_step);
}

bool rasterize_large(const LargeTriangle& t, const RasterTarget& out) {
  return HWY_DYNAMIC_DISPATCH(RasterizeLarge)(t, out);
}

std::size_t interpolate_tile(const InterpolateInput& in, float* const out[], std::int32_t* pixels) {
  return HWY_DYNAMIC_DISPATCH(InterpolateTile)(in, out, pixels);
}

void transform_vertices(const VertexInput& in, const VertexOutput& out) {
  HWY_DYNAMIC_DISPATCH(TransformVertices)(in, out);
}

std::size_t setup_triangles(const SetupInput& in, std::size_t n, const SetupOutput& out) {
  return HWY_DYNAMIC_DISPATCH(SetupTriangles)(in, n, out);
}

std::size_t rasterize_triangles(const RasterInput& in, const RasterTarget& out, std::size_t begin, std::size_t end,
                                std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count) {
  return HWY_DYNAMIC_DISPATCH(RasterizeTriangles)(in, out, begin, end, first_id, drawn, drawn_count);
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
