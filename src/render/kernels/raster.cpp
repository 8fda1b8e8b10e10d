// The rasterizer kernel for small and medium triangles: groups of triangles
// set up in SIMD, then drawn by samples or by 4 x 4 stamps.
// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels/raster.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include <bitset>

#include "render/kernels/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {

HWY_INLINE void SmallBoxes(const RasterInput& in, RasterGroup& g, BoxSamples& b);

// The box's samples in the tile (ceil and floor of the vertices' box / 256,
// inside the tile) and the lanes' codes: too large, drawing nothing, or stamps.
template <class VI, class M>
HWY_INLINE void StoreBox(const RasterInput& in, VI min_x, VI max_x, VI min_y, VI max_y, M large, RasterGroup& g) {
  const hn::DFromV<VI> di;
  const VI zero_i = hn::Zero(di), round_up = hn::Set(di, formats::subpixel_units - 1);
  const VI x0 = hn::Max(hn::ShiftRight<8>(hn::Add(min_x, round_up)), zero_i);
  const VI x1 = hn::Min(hn::ShiftRight<8>(max_x), hn::Set(di, in.width - 1));
  const VI y0 = hn::Max(hn::ShiftRight<8>(hn::Add(min_y, round_up)), zero_i);
  const VI y1 = hn::Min(hn::ShiftRight<8>(max_y), hn::Set(di, in.height - 1));
  const auto empty = hn::Or(hn::Gt(x0, x1), hn::Gt(y0, y1));
  hn::Store(hn::IfThenElse(large, hn::Set(di, 2), hn::IfThenZeroElse(empty, hn::Set(di, 1))), di, g.code);
  hn::Store(x0, di, g.x0), hn::Store(x1, di, g.x1), hn::Store(y0, di, g.y0), hn::Store(y1, di, g.y1);
}

// Whether SetupGroup codes triangle t too large (its box wider or taller
// than the kernel's span), in the same wrapping 32-bit differences.
HWY_INLINE bool TooLarge(const RasterInput& in, const BinnedTriangle& t) {
  std::int32_t x[3], y[3];
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t v = t.v[k];
    const std::size_t vertex = v < in.vertex_count ? v : v - in.vertex_count + in.clip_base;
    x[k] = in.screen[4 * vertex], y[k] = in.screen[4 * vertex + 1];
  }
  const auto span = [](const std::int32_t c[3]) {
    return static_cast<std::int32_t>(std::uint32_t(std::max({c[0], c[1], c[2]})) -
                                     std::uint32_t(std::min({c[0], c[1], c[2]})));
  };
  constexpr std::int32_t limit = raster_tile_size * formats::subpixel_units - 1;
  return span(x) > limit || span(y) > limit;
}

// The planes (StorePlane) of `count` varyings a vertex, fetched from base +
// first[k] (each lane's float index of vertex k's first) and multiplied by
// the vertex's 1/w: varying c's three rows from out + 3 c max_lanes.
// AVX-512: four at a time (LoadFours), the last four overlapping the ones
// before; fewer than four read from up to 4 - count floats before the
// vertex's (where there are such), so that nothing past its last is read.
// Elsewhere two at a time (GatherPair), the last alone where they are odd.
template <class VI>
HWY_INLINE void StoreVaryingPlanes(const PlaneCoefficients& p, const float* base, const VI first[3], const V w[3],
                                   int count, float* out) {
  const D df;
  const hn::RebindToSigned<D> di;
#if HWY_TARGET <= HWY_AVX3
  const int shift = count < 4 ? 4 - count : 0;
  HWY_ALIGN std::int32_t at[3][max_lanes];
  hn::Mask<D> shifted[3];
  for (int k = 0; k < 3; ++k) {
    const auto back = hn::Gt(first[k], hn::Set(di, shift - 1));
    shifted[k] = hn::RebindMask(df, back);
    hn::Store(hn::IfThenElse(back, hn::Sub(first[k], hn::Set(di, shift)), first[k]), di, at[k]);
  }
  for (int a = 0; a < count; a += 4) {
    const int c = count < 4 ? 0 : std::min(a, count - 4);
    V f[3][4];
    for (int k = 0; k < 3; ++k) {
      __m512 q[4];
      LoadFours(base + c, at[k], q);
      for (int j = 0; j < 4; ++j) f[k][j] = V{q[j]};
      if (shift)
        for (int j = 0; j + shift < 4; ++j) f[k][j] = hn::IfThenElse(shifted[k], V{q[j + shift]}, V{q[j]});
    }
    for (int j = a; j < std::min(a + 4, count); ++j)
      StorePlane(df, p, hn::Mul(f[0][j - c], w[0]), hn::Mul(f[1][j - c], w[1]), hn::Mul(f[2][j - c], w[2]),
                 out + 3 * j * max_lanes, max_lanes);
  }
#else
  const PairIndex<D> pairs[3] = {PairIndexOf(df, first[0]), PairIndexOf(df, first[1]), PairIndexOf(df, first[2])};
  for (int a = 0; a < count; a += 2) {
    const bool two = a + 1 < count;
    V f[3], next[3];
    for (int k = 0; k < 3; ++k) {
      if (two)
        GatherPair(df, base, pairs[k], a, f[k], next[k]);
      else
        f[k] = hn::GatherIndex(df, base, hn::Add(first[k], hn::Set(di, a)));
      f[k] = hn::Mul(f[k], w[k]);
      if (two) next[k] = hn::Mul(next[k], w[k]);
    }
    StorePlane(df, p, f[0], f[1], f[2], out + 3 * a * max_lanes, max_lanes);
    if (two) StorePlane(df, p, next[0], next[1], next[2], out + 3 * (a + 1) * max_lanes, max_lanes);
  }
#endif
}

// Gouraud's color planes of the group at tris (g.plane), once: from the
// vertices' colors (for each triangle's side) and the planes and 1/w that
// SetupGroup stored. Made when first needed, as most groups of a closed
// mesh's far side draw nothing.
HWY_INLINE void ColorPlanes(const RasterInput& in, const BinnedTriangle* tris, RasterGroup& g) {
  const RasterColors* colors = in.colors;
  if (g.color_planes || !colors || !colors->varyings) return;
  g.color_planes = true;
  const D df;
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  VI v[3], info;
  hn::LoadInterleaved4(di, reinterpret_cast<const std::int32_t*>(tris), v[0], v[1], v[2], info);
  const VI count = hn::Set(di, static_cast<std::int32_t>(in.vertex_count));
  const VI delta = hn::Set(di, static_cast<std::int32_t>(in.clip_base) - static_cast<std::int32_t>(in.vertex_count));
  const PlaneCoefficients p{hn::Load(df, g.a1), hn::Load(df, g.b1), hn::Load(df, g.a2), hn::Load(df, g.b2)};
  const V W[3] = {hn::Load(df, g.w[0]), hn::Load(df, g.w[1]), hn::Load(df, g.w[2])};
  StorePlane(df, p, W[0], W[1], W[2], g.plane[0][0], max_lanes);
  // Each vertex's colors for the triangle's side, divided by w.
  const VI front = hn::And(info, hn::Set(di, 1));
  const VI offset = hn::IfThenZeroElse(hn::Eq(front, hn::Set(di, 1)), hn::Set(di, colors->back));
  VI first[3];
  for (int k = 0; k < 3; ++k) {
    const VI vertex = hn::IfThenElse(hn::Lt(v[k], count), v[k], hn::Add(v[k], delta));
    first[k] = hn::Add(hn::Mul(vertex, hn::Set(di, colors->stride)), offset);
  }
  StoreVaryingPlanes(p, colors->varyings, first, W, colors->secondary ? 6 : 3, g.plane[1][0]);
}

// Sets up one group of lanes triangles (past m, copies of the last).
// small_boxes: where the small boxes' samples go (SmallBoxes), or null.
HWY_INLINE void SetupGroup(const RasterInput& in, const BinnedTriangle* tris, RasterGroup& g, BoxSamples* small_boxes) {
  const D df;
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  const auto* words = reinterpret_cast<const std::int32_t*>(tris);
  VI v[3], info;
  hn::LoadInterleaved4(di, words, v[0], v[1], v[2], info);
  const VI count = hn::Set(di, static_cast<std::int32_t>(in.vertex_count));
  const VI delta = hn::Set(di, static_cast<std::int32_t>(in.clip_base) - static_cast<std::int32_t>(in.vertex_count));
  const VI ox = hn::Set(di, in.tx0 * formats::subpixel_units), oy = hn::Set(di, in.ty0 * formats::subpixel_units);
  // Relative to the tile, and moved by the multisample shift.
  const VI mx = hn::Sub(hn::Set(di, in.shift_x), ox), my = hn::Sub(hn::Set(di, in.shift_y), oy);
  VI X[3], Y[3];
  V Z[3], W[3];
  for (int k = 0; k < 3; ++k) {
    v[k] = hn::IfThenElse(hn::Lt(v[k], count), v[k], hn::Add(v[k], delta));
#if HWY_TARGET == HWY_SCALAR
    const float* screen_f = reinterpret_cast<const float*>(in.screen);
    const VI word = hn::ShiftLeft<2>(v[k]);
    X[k] = hn::Add(hn::GatherIndex(di, in.screen, word), mx);
    Y[k] = hn::Add(hn::GatherIndex(di, in.screen, hn::Add(word, hn::Set(di, 1))), my);
    Z[k] = hn::GatherIndex(df, screen_f, hn::Add(word, hn::Set(di, 2)));
    W[k] = hn::GatherIndex(df, screen_f, hn::Add(word, hn::Set(di, 3)));
#elif HWY_TARGET <= HWY_AVX3
    HWY_ALIGN std::int32_t word[max_lanes];
    hn::Store(hn::ShiftLeft<2>(v[k]), di, word);
    __m512 xyzw[4];
    LoadFours(reinterpret_cast<const float*>(in.screen), word, xyzw);
    X[k] = hn::Add(hn::BitCast(di, V{xyzw[0]}), mx);
    Y[k] = hn::Add(hn::BitCast(di, V{xyzw[1]}), my);
    Z[k] = V{xyzw[2]}, W[k] = V{xyzw[3]};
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
    X[k] = hn::Add(hn::ConcatEven(di, xy_hi, xy_lo), mx);
    Y[k] = hn::Add(hn::ConcatOdd(di, xy_hi, xy_lo), my);
    Z[k] = hn::ConcatEven(df, zw_hi, zw_lo);
    W[k] = hn::ConcatOdd(df, zw_hi, zw_lo);
#endif
  }
  const VI min_x = hn::Min(X[0], hn::Min(X[1], X[2])), max_x = hn::Max(X[0], hn::Max(X[1], X[2]));
  const VI min_y = hn::Min(Y[0], hn::Min(Y[1], Y[2])), max_y = hn::Max(Y[0], hn::Max(Y[1], Y[2]));
  // What the other samples' groups are made from (ShiftGroup).
  hn::Store(min_x, di, g.min_x), hn::Store(max_x, di, g.max_x), hn::Store(min_y, di, g.min_y),
      hn::Store(max_y, di, g.max_y);
  hn::Store(hn::Add(X[0], ox), di, g.vx0), hn::Store(hn::Add(Y[0], oy), di, g.vy0), hn::Store(Z[0], df, g.vz0);
  const VI span = hn::Set(di, raster_tile_size * formats::subpixel_units - 1);
  const auto large = hn::Or(hn::Gt(hn::Sub(max_x, min_x), span), hn::Gt(hn::Sub(max_y, min_y), span));
  StoreBox(in, min_x, max_x, min_y, max_y, large, g);
  const VI zero_i = hn::Zero(di);
  // Edge functions E_k = (b - a) x (p - a) for edge a -> b, > 0 inside; a
  // sample on an edge belongs to it when it is a left edge (going down) or a
  // bottom edge (going right): the others test E - 1 >= 0.
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    const VI dx = hn::Sub(X[b], X[a]), dy = hn::Sub(Y[b], Y[a]);
    const auto owns_edge = hn::Or(hn::Lt(dy, zero_i), hn::And(hn::Eq(dy, zero_i), hn::Gt(dx, zero_i)));
    hn::Store(hn::Mul(dy, hn::Set(di, -formats::subpixel_units)), di, g.ea[k]);
    hn::Store(hn::ShiftLeft<8>(dx), di, g.eb[k]);
    const VI c = hn::Sub(hn::Mul(dy, X[a]), hn::Mul(dx, Y[a]));
    hn::Store(hn::Sub(c, hn::IfThenZeroElse(owns_edge, hn::Set(di, 1))), di, g.ec[k]);
  }
  // Barycentric and depth planes over pixel indices, relative to vertex 0.
  const V sub = hn::Set(df, 1.0f / static_cast<float>(formats::subpixel_units));
  const V fx0 = hn::Mul(hn::ConvertTo(df, hn::Add(X[0], ox)), sub);
  const V fy0 = hn::Mul(hn::ConvertTo(df, hn::Add(Y[0], oy)), sub);
  const V dx1 = hn::Mul(hn::ConvertTo(df, hn::Sub(X[1], X[0])), sub),
          dy1 = hn::Mul(hn::ConvertTo(df, hn::Sub(Y[1], Y[0])), sub);
  const V dx2 = hn::Mul(hn::ConvertTo(df, hn::Sub(X[2], X[0])), sub),
          dy2 = hn::Mul(hn::ConvertTo(df, hn::Sub(Y[2], Y[0])), sub);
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
  const RasterColors* colors = in.colors;
  const bool gouraud = colors && colors->varyings;
  if (in.planes || gouraud)
    for (int k = 0; k < 3; ++k) hn::Store(W[k], df, g.w[k]);
  // No pixel is nearer than the nearest vertex, less a margin for rounding.
  const V zlow = Clamp01(df, hn::Min(Z[0], hn::Min(Z[1], Z[2])));
  hn::Store(ConvertInRange(di, hn::Max(hn::Zero(df),
                                      hn::Sub(hn::Mul(zlow, hn::Set(df, formats::depth_scale)), hn::Set(df, 2.0f)))),
            di, g.zmin);
  // The color planes when first needed (ColorPlanes), where small boxes are
  // drawn by DrawSmallRun (AVX-512); elsewhere now.
  g.color_planes = false;
  if (HWY_TARGET > HWY_AVX3 || !small_boxes) ColorPlanes(in, tris, g);
  (void)info;

  if (small_boxes) SmallBoxes(in, g, *small_boxes);
}

// The lanes of v where m is true, in order, stored as a whole vector at
// out (past them, anything); returns how many. Targets of 4 or 8 lanes
// take the lanes' order from a table made once (Highway's Compress rebuilds
// its table on the stack at every call there).
template <size_t kLanes>
struct CompressOrder {
  std::uint8_t lane[1 << kLanes][kLanes];
  constexpr CompressOrder() : lane() {
    for (std::size_t bits = 0; bits < (std::size_t{1} << kLanes); ++bits) {
      std::size_t n = 0;
      for (std::size_t k = 0; k < kLanes; ++k)
        if (bits >> k & 1) lane[bits][n++] = static_cast<std::uint8_t>(k);
      for (std::size_t k = 0; n < kLanes; ++k)
        if (!(bits >> k & 1)) lane[bits][n++] = static_cast<std::uint8_t>(k);
    }
  }
};
template <class DI, class M>
HWY_INLINE std::size_t CompressTo(DI di, hn::Vec<DI> v, M m, std::int32_t* out) {
  constexpr std::size_t kLanes = hn::MaxLanes(di);
  if constexpr (!HWY_HAVE_SCALABLE && (kLanes == 4 || kLanes == 8)) {
    static constexpr CompressOrder<kLanes> order;
    std::uint8_t bytes[8] = {};
    hn::StoreMaskBits(di, m, bytes);
    const hn::Rebind<std::uint8_t, DI> d8;
    const auto lanes = hn::PromoteTo(di, hn::LoadU(d8, order.lane[bytes[0]]));
    hn::StoreU(hn::TableLookupLanes(v, hn::IndicesFromVec(di, lanes)), di, out);
    return static_cast<std::size_t>(std::popcount(bytes[0]));
  } else {
    hn::StoreU(hn::Compress(v, m), di, out);
    return hn::CountTrue(di, m);
  }
}

// What a small box's samples' gouraud colors are made from: the group's
// color planes, vertex 0 less the shift, and the boxes' corners.
struct BoxColors {
  V plane[7][3], fx, fy;
  hn::Vec<hn::RebindToSigned<D>> x0, y0;
  int planes;
  BoxColors(const RasterInput& in, const RasterGroup& g) {
    const D df;
    const hn::RebindToSigned<D> di;
    planes = in.colors->secondary ? 7 : 4;
    for (int c = 0; c < planes; ++c)
      for (int k = 0; k < 3; ++k) plane[c][k] = hn::Load(df, g.plane[c][k]);
    fx = hn::Sub(hn::Load(df, g.fx0), hn::Set(df, in.colors->shift_x));
    fy = hn::Sub(hn::Load(df, g.fy0), hn::Set(df, in.colors->shift_y));
    x0 = hn::Load(di, g.x0), y0 = hn::Load(di, g.y0);
  }
};

// The packed colors of a vector of listed samples (BoxSamples' codes),
// interpolated at the pixel centers as a stamp would.
template <class VI>
HWY_INLINE VI SampleColors(const RasterInput& in, const BoxColors& p, int shift, VI code) {
  const D df;
  const hn::RebindToSigned<D> di;
  const VI lane_of = hn::ShiftRight<6>(code);
  const auto li = hn::IndicesFromVec(di, lane_of);
  const auto lf = hn::IndicesFromVec(df, lane_of);
  // The sample's pixel, as SmallBoxes takes it.
  const VI x = hn::Add(hn::TableLookupLanes(p.x0, li), hn::And(code, hn::Set(di, (1 << shift) - 1)));
  const VI y = hn::Add(hn::TableLookupLanes(p.y0, li), hn::ShiftRightSame(hn::And(code, hn::Set(di, 63)), shift));
  V plane[7][3];
  for (int c = 0; c < p.planes; ++c)
    for (int k = 0; k < 3; ++k) plane[c][k] = hn::TableLookupLanes(p.plane[c][k], lf);
  const V pi = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.tx0), x)), hn::TableLookupLanes(p.fx, lf));
  const V pj = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.ty0), y)), hn::TableLookupLanes(p.fy, lf));
  return StampColors(plane, p.planes, pi, pj);
}

// Small boxes: each sample's coverage across the group, the lanes inside
// listed sample by sample as they are found (BoxSamples); then their
// depths, places and colors made a vector of listed samples at a time (only
// for the samples there are, however ragged the boxes), computed as a stamp
// would compute them.
HWY_INLINE void SmallBoxes(const RasterInput& in, RasterGroup& g, BoxSamples& b) {
  const D df;
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  const VI x0 = hn::Load(di, g.x0), x1 = hn::Load(di, g.x1), y0 = hn::Load(di, g.y0), y1 = hn::Load(di, g.y1);
  const VI one_i = hn::Set(di, 1), side = hn::Set(di, sample_side);
  const VI wide = hn::Sub(x1, x0), tall = hn::Sub(y1, y0);
  const auto tiny = hn::And(hn::Eq(hn::Load(di, g.code), one_i), hn::And(hn::Lt(wide, side), hn::Lt(tall, side)));
  b.count = 0;
  if (hn::AllFalse(di, tiny)) return;
  // The samples some lane needs: columns and rows up to the widest and tallest box.
  const int columns = 1 + hn::GetLane(hn::MaxOfLanes(di, hn::IfThenElseZero(tiny, wide)));
  const int rows = 1 + hn::GetLane(hn::MaxOfLanes(di, hn::IfThenElseZero(tiny, tall)));
  // Sample s at (x0 + s % 2^shift, y0 + s >> shift): boxes of at most 4
  // columns take 4 a row.
  const int shift = columns <= 4 ? 2 : 3;
  // The edge functions at the box's first sample, then stepped along its
  // rows (wrapping 32-bit sums, the same as the products).
  VI ea[3], eb[3], row_e[3];
  for (int k = 0; k < 3; ++k) {
    ea[k] = hn::Load(di, g.ea[k]), eb[k] = hn::Load(di, g.eb[k]);
    row_e[k] = hn::Add(hn::Add(hn::Load(di, g.ec[k]), hn::Mul(ea[k], x0)), hn::Mul(eb[k], y0));
  }
  // Each sample's lanes inside, listed as it is tested: lane << 6 | s.
  const VI lane_code = hn::ShiftLeft<6>(hn::Iota(di, 0));
  auto covered = hn::FirstN(di, 0);
  std::size_t n = 0;
  for (int r = 0; r < rows; ++r) {
    VI e[3] = {row_e[0], row_e[1], row_e[2]};
    const auto in_rows = hn::And(tiny, hn::Not(hn::Gt(hn::Add(y0, hn::Set(di, r)), y1)));
    for (int c = 0; c < columns; ++c) {
      const auto inside = hn::And(hn::And(hn::Not(hn::Gt(hn::Add(x0, hn::Set(di, c)), x1)), in_rows),
                                  hn::Gt(hn::Or(hn::Or(e[0], e[1]), e[2]), hn::Set(di, -1)));
      covered = hn::Or(covered, inside);
      n += CompressTo(di, hn::Or(lane_code, hn::Set(di, (r << shift) + c)), inside, b.lane + n);
      for (int k = 0; k < 3; ++k) e[k] = hn::Add(e[k], ea[k]);
    }
    for (int k = 0; k < 3; ++k) row_e[k] = hn::Add(row_e[k], eb[k]);
  }
  b.count = n;
  hn::StoreU(hn::Zero(di), di, b.lane + n);
  // A small box that covers no sample draws nothing.
  hn::Store(hn::IfThenElse(tiny, hn::IfThenElseZero(covered, hn::Set(di, 3)), hn::Load(di, g.code)), di, g.code);
  const std::size_t lanes = hn::Lanes(di);
  // Each covered sample's depth and place, a vector of them at a time, each
  // from its lane's values; and its color (gouraud) where DrawSmallRun
  // does not make the colors itself, for the samples that pass.
  b.shift = shift;
  const V za = hn::Load(df, g.za), zb = hn::Load(df, g.zb), zc = hn::Load(df, g.zc);
  const V zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  for (std::size_t i = 0; i < n; i += lanes) {
    const VI code = hn::Load(di, b.lane + i);
    const VI lane_of = hn::ShiftRight<6>(code);
    const auto li = hn::IndicesFromVec(di, lane_of);
    const auto lf = hn::IndicesFromVec(df, lane_of);
    const auto of = [&](V v) { return hn::TableLookupLanes(v, lf); };
    const VI x = hn::Add(hn::TableLookupLanes(x0, li), hn::And(code, hn::Set(di, (1 << shift) - 1)));
    const VI y = hn::Add(hn::TableLookupLanes(y0, li), hn::ShiftRightSame(hn::And(code, hn::Set(di, 63)), shift));
    // The 4 x 4 block's origin and the sample's place in it (as the stamps
    // take depth, on every target alike).
    const V sza = of(za), szb = of(zb);
    const VI sx = hn::And(x, hn::Set(di, ~3)), sy = hn::And(y, hn::Set(di, ~3));
    const V lx = hn::ConvertTo(df, hn::Sub(x, sx)), ly = hn::ConvertTo(df, hn::Sub(y, sy));
    const V z_origin =
        hn::Add(hn::Add(of(zc), hn::Mul(sza, hn::ConvertTo(df, sx))), hn::Mul(szb, hn::ConvertTo(df, sy)));
    const V z = hn::Add(z_origin, hn::Add(hn::Mul(lx, sza), hn::Mul(ly, szb)));
    const V depth = hn::MulAdd(hn::Min(hn::Max(z, zero), one), hn::Set(df, formats::depth_scale), hn::Set(df, 0.5f));
    hn::Store(ConvertInRange(di, depth), di, b.depth + i);
    // Its place in the tile: tile_index(x, y).
    const VI place = hn::Add(hn::Add(hn::ShiftLeft<8>(hn::ShiftRight<2>(y)), hn::ShiftLeft<4>(hn::ShiftRight<2>(x))),
                             hn::Add(hn::ShiftLeft<2>(hn::And(y, hn::Set(di, 3))), hn::And(x, hn::Set(di, 3))));
    static_assert(raster_tile_size == 64);
    hn::Store(place, di, b.at + i);
  }
#if HWY_TARGET > HWY_AVX3
  if (in.colors && in.colors->varyings) {
    const BoxColors p(in, g);
    for (std::size_t i = 0; i < n; i += lanes)
      hn::Store(SampleColors(in, p, shift, hn::Load(di, b.lane + i)), di, b.color + i);
  }
#endif
}

// Another sample's group from g, set up for the window moved by (dx, dy)
// more (1/256 pixel): what SetupGroup would set up for that window (in
// carries its shift), without fetching the vertices again. Only what differs
// from g is set (boxes, edge constants, vertex 0 and depth offsets); the
// rest is read from g. (Multisampling has no small boxes: see
// RasterizeSamples.)
HWY_INLINE void ShiftGroup(const RasterInput& in, const RasterGroup& g, std::int32_t dx, std::int32_t dy,
                           RasterGroup& out) {
  const D df;
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  const VI sx = hn::Set(di, dx), sy = hn::Set(di, dy);
  const VI min_x = hn::Add(hn::Load(di, g.min_x), sx), max_x = hn::Add(hn::Load(di, g.max_x), sx);
  const VI min_y = hn::Add(hn::Load(di, g.min_y), sy), max_y = hn::Add(hn::Load(di, g.max_y), sy);
  StoreBox(in, min_x, max_x, min_y, max_y, hn::Eq(hn::Load(di, g.code), hn::Set(di, 2)), out);
  // E_k's constant for the moved vertices: dy (x_a + dx) - dx_k (y_a + dy),
  // with the edge's dy = -ea / 256 and dx_k = eb / 256 (wrapping as SetupGroup's).
  for (int k = 0; k < 3; ++k) {
    const VI edge_dy = hn::Neg(hn::ShiftRight<8>(hn::Load(di, g.ea[k])));
    const VI edge_dx = hn::ShiftRight<8>(hn::Load(di, g.eb[k]));
    const VI moved = hn::Sub(hn::Mul(edge_dy, sx), hn::Mul(edge_dx, sy));
    hn::Store(hn::Add(hn::Load(di, g.ec[k]), moved), di, out.ec[k]);
  }
  const VI vx0 = hn::Add(hn::Load(di, g.vx0), sx), vy0 = hn::Add(hn::Load(di, g.vy0), sy);
  const V sub = hn::Set(df, 1.0f / static_cast<float>(formats::subpixel_units));
  const V fx0 = hn::Mul(hn::ConvertTo(df, vx0), sub), fy0 = hn::Mul(hn::ConvertTo(df, vy0), sub);
  hn::Store(fx0, df, out.fx0), hn::Store(fy0, df, out.fy0);
  const V za = hn::Load(df, g.za), zb = hn::Load(df, g.zb);
  const V zc = hn::Add(hn::Add(hn::Load(df, g.vz0), hn::Mul(za, hn::Sub(hn::Set(df, float(in.tx0)), fx0))),
                       hn::Mul(zb, hn::Sub(hn::Set(df, float(in.ty0)), fy0)));
  hn::Store(zc, df, out.zc);
}

// The group's small-box samples in lane order: lane l's are order[first[l]]
// to order[first[l + 1] - 1] (indices in b, in the list's order).
HWY_INLINE void LaneOrder(const BoxSamples& b, std::int32_t first[max_lanes + 1], std::int32_t* order) {
  std::int32_t at[max_lanes + 1] = {};
  for (std::size_t i = 0; i < b.count; ++i) ++at[(b.lane[i] >> 6) + 1];
  for (std::size_t l = 1; l <= max_lanes; ++l) at[l] += at[l - 1];
  std::copy_n(at, max_lanes + 1, first);
  for (std::size_t i = 0; i < b.count; ++i) order[at[b.lane[i] >> 6]++] = static_cast<std::int32_t>(i);
}

// Draws samples order[from] to order[to - 1] (one lane's) writing `value`
// (gouraud: their colors); returns whether one passed the depth test.
HWY_INLINE bool DrawSamples(const RasterInput& in, const RasterTarget& out, const BoxSamples& b,
                            const std::int32_t* order, int from, int to, std::uint32_t value) {
  const bool gouraud = in.colors && in.colors->varyings;
  bool any = false;
  for (int k = from; k < to; ++k) {
    const int i = order[k];
    const int p = b.at[i];
    const auto depth = static_cast<std::uint32_t>(b.depth[i]);
    if (depth < out.depth[p]) {  // GL_LESS
      out.depth[p] = depth;
      out.ids[p] = gouraud ? static_cast<std::uint32_t>(b.color[i]) : value;
      any = true;
    }
  }
  return any;
}

#if HWY_TARGET <= HWY_AVX3
// Whether this CPU detects conflicts (vpconflictd, AVX-512 CD) fast: AMD's
// Zen 4 and later, where SamePlaces takes a third of the time of the
// scatter and gather it replaces (Zen 5, measured). Intel's cores are
// left to the scatter: their vpconflictd on 16 lanes is listed at over 20
// cycles (the published figure; not measured on Intel).
HWY_INLINE bool FastConflicts() {
  static const bool fast = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512cd") && __builtin_cpu_is("amd");
  }();
  return fast;
}

// Whether two of the m places at `at` are equal, by vpconflictd: each
// vector of 16 against itself, and each pair of vectors as four vectors of
// 8 + 8 (their halves). Lanes past m get values no place has. Compiled for
// AVX-512 CD, which Highway's AVX3 target leaves out: called only where
// FastConflicts.
HWY_NOINLINE __attribute__((target(HWY_TARGET_STR ",avx512cd"))) bool SamePlaces(const std::int32_t* at, int m) {
  const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  const auto vector = [&](int i) {
    const __mmask16 some = _mm512_cmplt_epi32_mask(_mm512_add_epi32(iota, _mm512_set1_epi32(i)), _mm512_set1_epi32(m));
    // Past m: 2^16 + the lane's index, unlike any place (below 2^12) or other lane.
    return _mm512_mask_loadu_epi32(_mm512_add_epi32(iota, _mm512_set1_epi32((1 << 16) + i)), some, at + i);
  };
  __m512i same = _mm512_setzero_si512();
  for (int i = 0; i < m; i += 16) {
    const __m512i a = vector(i);
    same = _mm512_or_si512(same, _mm512_conflict_epi32(a));
    for (int j = i + 16; j < m; j += 16) {
      const __m512i b = vector(j);
      same = _mm512_or_si512(same, _mm512_conflict_epi32(_mm512_shuffle_i64x2(a, b, 0x44)));
      same = _mm512_or_si512(same, _mm512_conflict_epi32(_mm512_shuffle_i64x2(a, b, 0xEE)));
      same = _mm512_or_si512(same, _mm512_conflict_epi32(_mm512_shuffle_i64x2(a, b, 0x4E)));
      same = _mm512_or_si512(same, _mm512_conflict_epi32(_mm512_shuffle_i64x2(a, b, 0xE4)));
    }
  }
  return _mm512_test_epi32_mask(same, same) != 0;
}
#endif

// Draws the small boxes of the lanes in `run` (bits, in lane order; code
// 3), as DrawSamples would lane after lane: lane l writes value[l] (gouraud:
// its samples' colors), or with `numbered` the next id (next_id on) for
// each lane that draws, as the lane loop numbers them. Returns the lanes
// that drew.
HWY_INLINE std::uint64_t DrawSmallRun(const RasterInput& in, const RasterTarget& out, const BinnedTriangle* tris,
                                      RasterGroup& g, BoxSamples& b, std::uint64_t run, const std::uint32_t* value,
                                      bool numbered, std::uint32_t next_id) {
  std::uint64_t drew = 0;
#if HWY_TARGET <= HWY_AVX3
  const bool gouraud = in.colors && in.colors->varyings;
  // A vector of samples at a time where no two of the samples that pass
  // the depth test (against the depths before the run) are in one pixel:
  // then each pixel has one writer, and the order does not matter (a sample
  // that fails against the depth before fails against any the run writes).
  // The passing samples are listed together first (fewer vectors to
  // scatter); then two in one pixel found by SamePlaces, or where that is
  // slow by each one's index in the list written at its pixel in `owner`
  // and read back (one that finds another's shares its pixel); where two
  // share one, the lanes are drawn in turn.
  static_assert(max_lanes == 16);
  HWY_ALIGN std::int32_t owner[raster_tile_size * raster_tile_size];
  const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  // The run's samples: valid(i), those of vector i.
  const int to = static_cast<int>(b.count);
  const __m512i run_lanes = _mm512_set1_epi32(static_cast<std::int32_t>(run)), one = _mm512_set1_epi32(1);
  HWY_ALIGN std::int32_t passed[BoxSamples::room + 16], passed_at[BoxSamples::room + 16],
      passed_depth[BoxSamples::room + 16];
  int m = 0;
  for (int i = 0; i < to; i += 16) {
    const __m512i code = _mm512_loadu_si512(b.lane + i);
    const __m512i place = _mm512_loadu_si512(b.at + i);
    const __m512i depth = _mm512_loadu_si512(b.depth + i);
    const __mmask16 valid = static_cast<__mmask16>(
        _mm512_cmplt_epi32_mask(_mm512_add_epi32(iota, _mm512_set1_epi32(i)), _mm512_set1_epi32(to)) &
        _mm512_test_epi32_mask(_mm512_srlv_epi32(run_lanes, _mm512_srli_epi32(code, 6)), one));
    const __m512i old = _mm512_mask_i32gather_epi32(depth, valid, place, out.depth, 4);
    const __mmask16 pass = _mm512_mask_cmplt_epu32_mask(valid, depth, old);  // GL_LESS
    _mm512_storeu_si512(passed + m, _mm512_maskz_compress_epi32(pass, code));
    _mm512_storeu_si512(passed_at + m, _mm512_maskz_compress_epi32(pass, place));
    _mm512_storeu_si512(passed_depth + m, _mm512_maskz_compress_epi32(pass, depth));
    m += std::popcount(static_cast<unsigned>(pass));
  }
  if (m == 0) return 0;
  ColorPlanes(in, tris, g);
  // The passing samples of vector i: those before m.
  const auto some = [&](int i) {
    return _mm512_cmplt_epi32_mask(_mm512_add_epi32(iota, _mm512_set1_epi32(i)), _mm512_set1_epi32(m));
  };
  // SamePlaces' pairs of vectors grow as the square of the count, the
  // scatter's as the count (a microbenchmark on Zen 5: 40 places 10 against
  // 28 ns, 64 18 against 38, 128 about 72 against 75); in the 235k gouraud
  // frame a cap of 96 drew fastest of none, 64 and 96.
  constexpr int most_for_conflicts = 96;
  bool shared = false;
  if (FastConflicts() && !in.shared_by_scatter && m <= most_for_conflicts) {
    shared = SamePlaces(passed_at, m);
  } else {
    for (int i = 0; i < m; i += 16)
      _mm512_mask_i32scatter_epi32(owner, some(i), _mm512_load_si512(passed_at + i),
                                   _mm512_add_epi32(iota, _mm512_set1_epi32(i)), 4);
    for (int i = 0; i < m; i += 16) {
      const __mmask16 passing = some(i);
      const __m512i index = _mm512_add_epi32(iota, _mm512_set1_epi32(i));
      const __m512i found = _mm512_mask_i32gather_epi32(index, passing, _mm512_load_si512(passed_at + i), owner, 4);
      shared = shared || _mm512_mask_cmpneq_epi32_mask(passing, found, index) != 0;
    }
  }
  if (!shared) {
    // The passing depths written, and the lanes that drew.
    __m512i lanes_drew = _mm512_setzero_si512();
    for (int i = 0; i < m; i += 16) {
      const __mmask16 passing = some(i);
      _mm512_mask_i32scatter_epi32(out.depth, passing, _mm512_load_si512(passed_at + i),
                                   _mm512_load_si512(passed_depth + i), 4);
      const __m512i lane = _mm512_srli_epi32(_mm512_load_si512(passed + i), 6);
      lanes_drew = _mm512_or_si512(lanes_drew, _mm512_maskz_sllv_epi32(passing, one, lane));
    }
    const auto part_drew = static_cast<std::uint64_t>(static_cast<std::uint32_t>(_mm512_reduce_or_epi32(lanes_drew)));
    drew |= part_drew;
    if (!gouraud) {
      // What each lane writes, then written where its samples passed.
      HWY_ALIGN std::uint32_t lane_value[16] = {};
      if (numbered) {
        for (std::uint64_t bits = part_drew; bits; bits &= bits - 1) lane_value[std::countr_zero(bits)] = next_id++;
      } else {
        std::memcpy(lane_value, value, sizeof lane_value);
      }
      const __m512i values = _mm512_load_si512(lane_value);
      for (int i = 0; i < m; i += 16) {
        const __m512i written = _mm512_permutexvar_epi32(_mm512_srli_epi32(_mm512_load_si512(passed + i), 6), values);
        _mm512_mask_i32scatter_epi32(out.ids, some(i), _mm512_load_si512(passed_at + i), written, 4);
      }
      return drew;
    }
    // Gouraud: the colors of the samples that passed only.
    const BoxColors p(in, g);
    const hn::RebindToSigned<D> di;
    for (int i = 0; i < m; i += 16) {
      const auto rgb = SampleColors(in, p, b.shift, hn::Load(di, passed + i));
      _mm512_mask_i32scatter_epi32(out.ids, some(i), _mm512_load_si512(passed_at + i), rgb.raw, 4);
    }
    return drew;
  }
  if (gouraud) {  // the colors the lists lack here
    const BoxColors p(in, g);
    const hn::RebindToSigned<D> di;
    for (std::size_t i = 0; i < b.count; i += 16)
      hn::Store(SampleColors(in, p, b.shift, hn::Load(di, b.lane + i)), di, b.color + i);
  }
#else
  (void)g, (void)tris;  // the samples' colors are in b already
#endif
  std::int32_t first[max_lanes + 1];
  HWY_ALIGN std::int32_t order[BoxSamples::room];
  LaneOrder(b, first, order);
  for (; run; run &= run - 1) {
    const auto l = static_cast<std::size_t>(std::countr_zero(run));
    if (DrawSamples(in, out, b, order, first[l], first[l + 1], numbered ? next_id : value[l])) {
      drew |= std::uint64_t{1} << l;
      if (numbered) ++next_id;
    }
  }
  return drew;
}

// Column l of rows[0 .. count) (a float a row, max_lanes a row) to
// out(l), for each lane l whose bit is set in `columns`: the rows
// transposed in registers first, by eights on AVX-512 (below), elsewhere by
// fours (each lane's four then a 128-bit block) and the rest one by one.
template <class Out>
HWY_INLINE void CopyOutColumns(const float (*rows)[max_lanes], std::size_t count, std::uint64_t columns,
                               const Out& out) {
#if HWY_TARGET <= HWY_AVX3
  // Sixteen lanes: the rows by eights (the last eight padded with row 0),
  // each eight transposed in registers to each lane's eight floats (lanes l
  // and l + 4 in one vector), then each lane's eights stored whole, the
  // last one's store masked to the rows there are.
  HWY_ALIGN float eights[(5 + 3 * max_varyings + 7) / 8][8][16];
  const std::size_t groups = (count + 7) / 8;
  alignas(64) static constexpr std::int32_t low_lanes[16] = {0, 1, 2, 3, 16, 17, 18, 19, 4, 5, 6, 7, 20, 21, 22, 23};
  alignas(64) static constexpr std::int32_t high_lanes[16] = {8,  9,  10, 11, 24, 25, 26, 27,
                                                              12, 13, 14, 15, 28, 29, 30, 31};
  const __m512i low = _mm512_load_si512(low_lanes), high = _mm512_load_si512(high_lanes);
  for (std::size_t g = 0; g < groups; ++g) {
    __m512 r[8];
    for (std::size_t k = 0; k < 8; ++k) r[k] = _mm512_load_ps(rows[8 * g + k < count ? 8 * g + k : 0]);
    __m512 t[8], u[8];
    for (int k = 0; k < 8; k += 2)
      t[k] = _mm512_unpacklo_ps(r[k], r[k + 1]), t[k + 1] = _mm512_unpackhi_ps(r[k], r[k + 1]);
    // u[q] (rows 0-3) and u[4 + q] (rows 4-7): lane 4 b + q in 128-bit block b.
    for (int h = 0; h < 8; h += 4) {
      u[h] = _mm512_shuffle_ps(t[h], t[h + 2], 0x44);
      u[h + 1] = _mm512_shuffle_ps(t[h], t[h + 2], 0xEE);
      u[h + 2] = _mm512_shuffle_ps(t[h + 1], t[h + 3], 0x44);
      u[h + 3] = _mm512_shuffle_ps(t[h + 1], t[h + 3], 0xEE);
    }
    // eights[g][2 q + m / 2][8 (m % 2) ...]: lane 4 m + q's eight rows.
    for (int q = 0; q < 4; ++q) {
      _mm512_store_ps(eights[g][2 * q], _mm512_permutex2var_ps(u[q], low, u[4 + q]));
      _mm512_store_ps(eights[g][2 * q + 1], _mm512_permutex2var_ps(u[q], high, u[4 + q]));
    }
  }
  const hn::CappedTag<float, 8> d8;
  const auto last = hn::FirstN(d8, count - 8 * (groups - 1));
  for (; columns; columns &= columns - 1) {
    const auto l = static_cast<std::size_t>(std::countr_zero(columns));
    float* to = out(l);
    const std::size_t q = l % 4, m = l / 4, at = 8 * (m % 2);
    for (std::size_t g = 0; g + 1 < groups; ++g)
      hn::StoreU(hn::Load(d8, &eights[g][2 * q + m / 2][at]), d8, to + 8 * g);
    hn::BlendedStore(hn::Load(d8, &eights[groups - 1][2 * q + m / 2][at]), last, d8, to + 8 * (groups - 1));
  }
#else
  std::size_t by_four = 0;
#if HWY_TARGET != HWY_SCALAR
  const D df;
  const hn::Repartition<std::uint64_t, D> du;
  // Lane l's four rows from r in chunks[r / 4][l % 4][4 (l / 4) ...].
  HWY_ALIGN float chunks[(5 + 3 * max_varyings) / 4][4][max_lanes];
  for (; by_four + 4 <= count; by_four += 4) {
    const V r0 = hn::Load(df, rows[by_four]), r1 = hn::Load(df, rows[by_four + 1]);
    const V r2 = hn::Load(df, rows[by_four + 2]), r3 = hn::Load(df, rows[by_four + 3]);
    const auto a = hn::BitCast(du, hn::InterleaveLower(df, r0, r1)),
               b = hn::BitCast(du, hn::InterleaveUpper(df, r0, r1));
    const auto c = hn::BitCast(du, hn::InterleaveLower(df, r2, r3)),
               e = hn::BitCast(du, hn::InterleaveUpper(df, r2, r3));
    float(*to)[max_lanes] = chunks[by_four / 4];
    hn::Store(hn::BitCast(df, hn::InterleaveLower(du, a, c)), df, to[0]);
    hn::Store(hn::BitCast(df, hn::InterleaveUpper(du, a, c)), df, to[1]);
    hn::Store(hn::BitCast(df, hn::InterleaveLower(du, b, e)), df, to[2]);
    hn::Store(hn::BitCast(df, hn::InterleaveUpper(du, b, e)), df, to[3]);
  }
#endif
  for (; columns; columns &= columns - 1) {
    const auto l = static_cast<std::size_t>(std::countr_zero(columns));
    float* to = out(l);
#if HWY_TARGET != HWY_SCALAR
    for (std::size_t r = 0; r < by_four; r += 4) std::memcpy(to + r, &chunks[r / 4][l % 4][4 * (l / 4)], 16);
#endif
    for (std::size_t r = by_four; r < count; ++r) to[r] = rows[r][l];
  }
#endif
}

// The planes of the group's lanes that drew (bit l of `drew`, lane l's id
// ids[l]) to in.planes: computed across the group at once, in
// triangle_planes' arithmetic, then each drawn lane's copied out.
HWY_INLINE void WritePlanes(const RasterInput& in, const RasterGroup& g, const BinnedTriangle* tris, std::uint64_t drew,
                            const std::uint32_t* ids) {
  const D df;
  const hn::RebindToSigned<D> di;
  const int count = in.stride;
  const std::size_t record = 5 + 3 * static_cast<std::size_t>(count);
  HWY_ALIGN float planes[5 + 3 * max_varyings][max_lanes];
  const PlaneCoefficients p{hn::Load(df, g.a1), hn::Load(df, g.b1), hn::Load(df, g.a2), hn::Load(df, g.b2)};
  const V w[3] = {hn::Load(df, g.w[0]), hn::Load(df, g.w[1]), hn::Load(df, g.w[2])};
  hn::Store(hn::Load(df, g.fx0), df, planes[0]), hn::Store(hn::Load(df, g.fy0), df, planes[1]);
  StorePlane(df, p, w[0], w[1], w[2], planes[2], max_lanes);
  if (count > 0) {
    // Each vertex's first varying, as a float index (below 2^31, as the
    // vertices' colors in SetupGroup).
    hn::Vec<decltype(di)> v[3], info;
    hn::LoadInterleaved4(di, reinterpret_cast<const std::int32_t*>(tris), v[0], v[1], v[2], info);
    const auto vertex_count = hn::Set(di, static_cast<std::int32_t>(in.vertex_count));
    const auto delta =
        hn::Set(di, static_cast<std::int32_t>(in.clip_base) - static_cast<std::int32_t>(in.vertex_count));
    for (auto& vk : v)
      vk = hn::Mul(hn::IfThenElse(hn::Lt(vk, vertex_count), vk, hn::Add(vk, delta)), hn::Set(di, count));
    StoreVaryingPlanes(p, in.varyings, v, w, count, planes[5]);
  }
  CopyOutColumns(planes, record, drew, [&](std::size_t l) { return in.planes + std::size_t{ids[l]} * record; });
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
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), scale = hn::Set(df, formats::depth_scale),
           half = hn::Set(df, 0.5f);
  const auto zmin = static_cast<std::uint32_t>(g.zmin[l]);
  if ((g.x1[l] >> 2) - (g.x0[l] >> 2) > 1 || (g.y1[l] >> 2) - (g.y0[l] >> 2) > 1) {
    // Hidden already where every block of the box is nearer than the
    // triangle can be: then none of the work below. (A box in at most 2 x 2
    // blocks was looked at with its group, LanesToVisit; each stamp below
    // looks at its block again.)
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
      // Depth from the 4 x 4 block's origin, whatever the stamp's shape (the
      // lanes of the target), so that every target computes the same depths.
      const int bx = x & ~3, by = y & ~3;
      const VF block_offset = x == bx && y == by
                                  ? zoff
                                  : hn::Add(hn::Mul(hn::ConvertTo(df, hn::Add(lx, hn::Set(di, x - bx))), za),
                                            hn::Mul(hn::ConvertTo(df, hn::Add(ly, hn::Set(di, y - by))), zb));
      VF z = hn::Add(hn::Set(df, g.zc[l] + g.za[l] * float(bx) + g.zb[l] * float(by)), block_offset);
      z = hn::Min(hn::Max(z, zero), one);
      // Depths are below 2^24 and compare alike as signed integers.
      const VI d = ConvertInRange(di, hn::MulAdd(z, scale, half));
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
        const VF pi = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.tx0 + x), lx)),
                              hn::Set(df, g.fx0[l] - in.colors->shift_x));
        const VF pj = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, in.ty0 + y), ly)),
                              hn::Set(df, g.fy0[l] - in.colors->shift_y));
        written = StampColors(plane, planes, pi, pj);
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

// Multisampling: what the sample stamps read in sample 0's group, from the
// samples' groups g (see RasterGroup::all_x0).
HWY_INLINE void GatherSamples(const RasterInput sample_in[], RasterGroup g[]) {
  const D df;
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  static_assert(max_raster_samples == 4);
  VI x0 = hn::Set(di, raster_tile_size), x1 = hn::Set(di, -1), y0 = x0, y1 = x1, on[4], ec[3][4];
  V zc[4], fx[4], fy[4];
  const RasterColors* colors = sample_in[0].colors;
  const bool gouraud = colors && colors->varyings;
  for (int k = 0; k < 4; ++k) {
    const RasterGroup& gk = g[k];
    const auto drawn = hn::Ne(hn::Load(di, gk.code), hn::Zero(di));
    on[k] = hn::VecFromMask(di, drawn);
    x0 = hn::IfThenElse(drawn, hn::Min(x0, hn::Load(di, gk.x0)), x0);
    x1 = hn::IfThenElse(drawn, hn::Max(x1, hn::Load(di, gk.x1)), x1);
    y0 = hn::IfThenElse(drawn, hn::Min(y0, hn::Load(di, gk.y0)), y0);
    y1 = hn::IfThenElse(drawn, hn::Max(y1, hn::Load(di, gk.y1)), y1);
    for (int e = 0; e < 3; ++e) ec[e][k] = hn::Load(di, gk.ec[e]);
    zc[k] = hn::Load(df, gk.zc);
    fx[k] = fy[k] = hn::Zero(df);
    if (gouraud)
      fx[k] = hn::Sub(hn::Load(df, gk.fx0), hn::Set(df, sample_in[k].colors->shift_x)),
      fy[k] = hn::Sub(hn::Load(df, gk.fy0), hn::Set(df, sample_in[k].colors->shift_y));
  }
  RasterGroup& shared = g[0];
  hn::Store(x0, di, shared.all_x0), hn::Store(x1, di, shared.all_x1), hn::Store(y0, di, shared.all_y0),
      hn::Store(y1, di, shared.all_y1);
  hn::StoreInterleaved4(on[0], on[1], on[2], on[3], di, shared.by_sample_on);
  for (int e = 0; e < 3; ++e) hn::StoreInterleaved4(ec[e][0], ec[e][1], ec[e][2], ec[e][3], di, shared.by_sample_ec[e]);
  hn::StoreInterleaved4(zc[0], zc[1], zc[2], zc[3], df, shared.by_sample_zc);
  hn::StoreInterleaved4(fx[0], fx[1], fx[2], fx[3], df, shared.by_sample_fx);
  hn::StoreInterleaved4(fy[0], fy[1], fy[2], fy[3], df, shared.by_sample_fy);
}

// Rasterizes lane `l` by sample stamps into the samples' buffers, every
// sample whose group draws here (code not 0) from one walk over their boxes
// together: each sample's pixels as StampTriangle draws them into a tile of
// the sample's own. g: sample 0's group, with what GatherSamples gathered of
// every sample's. Returns whether a sample passed the depth test.
HWY_INLINE bool StampSamples(const RasterInput sample_in[], const RasterTarget& out, const RasterGroup& g,
                             std::size_t l, std::uint32_t id) {
  const StampTag di;
  const hn::Rebind<float, decltype(di)> df;
  using VI = hn::Vec<decltype(di)>;
  using VF = hn::Vec<decltype(df)>;
  const SampleStampShape stamp = SampleStamp();
  const int sw = stamp.pixels;
  const int x0 = g.all_x0[l], x1 = g.all_x1[l], y0 = g.all_y0[l], y1 = g.all_y1[l];
  const auto zmin = static_cast<std::uint32_t>(g.zmin[l]);
  if ((x1 >> 2) - (x0 >> 2) > 1 || (y1 >> 2) - (y0 >> 2) > 1) {
    // Hidden already where every block of the boxes is nearer than the
    // triangle can be: then none of the work below. (Boxes in at most 2 x 2
    // blocks were looked at with their group, LanesToVisit; each stamp below
    // looks at its block again.)
    bool open = false;
    for (int by = y0 >> 2; by <= y1 >> 2 && !open; ++by)
      for (int bx = x0 >> 2; bx <= x1 >> 2 && !open; ++bx) open = out.block_max[by * 16 + bx] > zmin;
    if (!open) return false;
  }
  // What differs by sample.
  const std::int32_t* on = g.by_sample_on + 4 * l;
  const std::int32_t* ec[3] = {g.by_sample_ec[0] + 4 * l, g.by_sample_ec[1] + 4 * l,
                               g.by_sample_ec[2] + 4 * l};
  const float *zc = g.by_sample_zc + 4 * l, *fx = g.by_sample_fx + 4 * l, *fy = g.by_sample_fy + 4 * l;
  const RasterColors* colors = sample_in[0].colors;
  const bool gouraud = colors && colors->varyings;
  const VI iota = hn::Iota(di, 0);
  const VI px = hn::ShiftRightSame(iota, stamp.sample_shift);  // the lane's pixel in the stamp
  const VF za = hn::Set(df, g.za[l]), zb = hn::Set(df, g.zb[l]);
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), scale = hn::Set(df, formats::depth_scale),
           half = hn::Set(df, 0.5f);
  const int planes = gouraud ? (colors->secondary ? 7 : 4) : 0;
  VF plane[7][3];
  for (int c = 0; c < planes; ++c)
    for (int k = 0; k < 3; ++k) plane[c][k] = hn::Set(df, g.plane[c][k][l]);
  const VI value = hn::Set(di, static_cast<std::int32_t>(colors && !gouraud ? g.flat[l] : id));
  // The blocks drawn in, their largest depths set at the end (until then a
  // block's skip reads its largest depth as it was before: never less).
  std::uint64_t drew[raster_tile_size * raster_tile_size / 16 / 64] = {};
  const int x_first = x0 & ~(sw - 1);
  for (int first = 0; first < max_raster_samples; first += stamp.samples) {
    const auto drawing = hn::Ne(PerSample(di, on, first), hn::Zero(di));
    if (hn::AllFalse(di, drawing)) continue;
    // Edge functions at the stamps' samples, stepped from stamp to stamp (exact: integers).
    VI row[3], step_x[3], step_y[3];
    for (int k = 0; k < 3; ++k) {
      row[k] = hn::Add(hn::Add(PerSample(di, ec[k], first), hn::Mul(px, hn::Set(di, g.ea[k][l]))),
                       hn::Set(di, g.ea[k][l] * x_first + g.eb[k][l] * y0));
      step_x[k] = hn::Set(di, g.ea[k][l] * sw), step_y[k] = hn::Set(di, g.eb[k][l]);
    }
    const VF zck = PerSample(df, zc, first);
    VF fxk = zero, fyk = zero;
    if (gouraud) fxk = PerSample(df, fx, first), fyk = PerSample(df, fy, first);
    for (int y = y0; y <= y1; ++y) {
      VI e[3] = {row[0], row[1], row[2]};
      for (int k = 0; k < 3; ++k) row[k] = hn::Add(row[k], step_y[k]);
      const int by = y & ~3;
      // Depth from the 4 x 4 block's origin, as StampTriangle takes it.
      const VF row_offset = hn::Mul(hn::ConvertTo(df, hn::Set(di, y - by)), zb);
      VF pj = zero;
      if (gouraud) pj = hn::Sub(hn::ConvertTo(df, hn::Set(di, sample_in[0].ty0 + y)), fyk);
      for (int x = x_first; x <= x1; x += sw) {
        const VI e0 = e[0], e1 = e[1], e2 = e[2];
        for (int k = 0; k < 3; ++k) e[k] = hn::Add(e[k], step_x[k]);
        const int block = tile_index(x, by) >> 4;
        // Hidden where the block is nearer throughout: nothing here can pass GL_LESS.
        if (out.block_max[block] <= zmin) continue;
        const auto inside = hn::And(drawing, hn::Gt(hn::Or(hn::Or(e0, e1), e2), hn::Set(di, -1)));  // all E >= 0
        if (hn::AllFalse(di, inside)) continue;
        const int bx = x & ~3;
        const VF block_offset = hn::Add(hn::Mul(hn::ConvertTo(df, hn::Add(px, hn::Set(di, x - bx))), za), row_offset);
        VF z =
            hn::Add(hn::Add(hn::Add(zck, hn::Set(df, g.za[l] * float(bx))), hn::Set(df, g.zb[l] * float(by))),
                    block_offset);
        z = hn::Min(hn::Max(z, zero), one);
        // Depths are below 2^24 and compare alike as signed integers.
        const VI d = ConvertInRange(di, hn::MulAdd(z, scale, half));
        const int at = sample_index(tile_index(x, y), first);
        std::int32_t* dp = reinterpret_cast<std::int32_t*>(out.depth) + at;
        std::int32_t* ip = reinterpret_cast<std::int32_t*>(out.ids) + at;
        const VI old = hn::Load(di, dp);
        const auto pass = hn::And(inside, hn::Lt(d, old));  // GL_LESS
        if (hn::AllFalse(di, pass)) continue;
        hn::Store(hn::IfThenElse(pass, d, old), di, dp);
        VI written = value;
        if (gouraud) {
          // Interpolated at the pixel center, as StampTriangle does.
          const VF pi = hn::Sub(hn::ConvertTo(df, hn::Add(hn::Set(di, sample_in[0].tx0 + x), px)), fxk);
          written = StampColors(plane, planes, pi, pj);
        }
        hn::Store(hn::IfThenElse(pass, written, hn::Load(di, ip)), di, ip);
        drew[block >> 6] |= std::uint64_t{1} << (block & 63);
      }
    }
  }
  return SetDrawnBlocks(drew, out, true);
}

// The group's first m lanes to visit, in order, as bits: those too large
// for the kernel, and those that may draw here. A lane whose box (the
// samples' boxes together with several samples) lies in at most 2 x 2
// blocks, each nearer throughout than the triangle can be, draws nothing, and
// still draws nothing after the lanes before it: a block's largest depth
// only falls.
HWY_INLINE std::uint64_t LanesToVisit(const RasterGroup& g, bool samples, const RasterTarget& out, std::size_t m) {
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  const VI code = hn::Load(di, g.code), zero = hn::Zero(di), two = hn::Set(di, 2);
  const VI x0 = hn::Load(di, samples ? g.all_x0 : g.x0), x1 = hn::Load(di, samples ? g.all_x1 : g.x1);
  const VI y0 = hn::Load(di, samples ? g.all_y0 : g.y0), y1 = hn::Load(di, samples ? g.all_y1 : g.y1);
  const auto large = hn::Eq(code, two);
  const auto drawn = hn::AndNot(large, samples ? hn::Gt(x1, hn::Set(di, -1)) : hn::Not(hn::Eq(code, zero)));
  // Looked at: the lanes drawn by stamps (at one sample, small boxes cost
  // DrawSamples less than the look).
  const auto stamped = samples ? drawn : hn::Eq(code, hn::Set(di, 1));
  const VI bx0 = hn::ShiftRight<2>(x0), bx1 = hn::ShiftRight<2>(x1);
  const VI by0 = hn::ShiftRight<2>(y0), by1 = hn::ShiftRight<2>(y1);
  const auto near = hn::And(stamped, hn::And(hn::Lt(hn::Sub(bx1, bx0), two), hn::Lt(hn::Sub(by1, by0), two)));
  auto visit = hn::Or(large, drawn);
  if (!hn::AllFalse(di, near)) {
    static_assert(raster_tile_size / 4 == 16);
    const auto block = [&](VI bx, VI by) { return hn::IfThenElseZero(near, hn::Add(hn::ShiftLeft<4>(by), bx)); };
    const auto* block_max = reinterpret_cast<const std::int32_t*>(out.block_max);
    const VI largest = hn::Max(hn::Max(hn::GatherIndex(di, block_max, block(bx0, by0)),
                                       hn::GatherIndex(di, block_max, block(bx1, by0))),
                               hn::Max(hn::GatherIndex(di, block_max, block(bx0, by1)),
                                       hn::GatherIndex(di, block_max, block(bx1, by1))));
    // Depths are below 2^24 and compare alike as signed integers.
    const auto hidden = hn::AndNot(hn::Gt(largest, hn::Load(di, g.zmin)), near);
    visit = hn::AndNot(hidden, visit);
  }
  std::uint8_t bytes[8] = {};
  hn::StoreMaskBits(di, visit, bytes);
  std::uint64_t bits;
  std::memcpy(&bits, bytes, sizeof bits);
  return m < 64 ? bits & ((std::uint64_t{1} << m) - 1) : bits;
}

// Fetches the vertices' screen positions of the m triangles at tris (at
// most a group), and for a whole group their gouraud colors or phong
// varyings; a whole group's addresses made in SIMD.
HWY_INLINE void PrefetchVertices(const RasterInput& in, const BinnedTriangle* tris, std::size_t m) {
  const hn::RebindToSigned<D> di;
  const std::size_t lanes = hn::Lanes(di);
  if (m < lanes) {
    for (std::size_t k = 0; k < m; ++k)
      for (const std::uint32_t v : tris[k].v)
        hwy::Prefetch(in.screen + 4 * (v < in.vertex_count ? v : v - in.vertex_count + in.clip_base));
    return;
  }
  hn::Vec<decltype(di)> v[3], info;
  hn::LoadInterleaved4(di, reinterpret_cast<const std::int32_t*>(tris), v[0], v[1], v[2], info);
  const auto count = hn::Set(di, static_cast<std::int32_t>(in.vertex_count));
  const auto delta = hn::Set(di, static_cast<std::int32_t>(in.clip_base) - static_cast<std::int32_t>(in.vertex_count));
  // Gouraud's colors in the raster, or the varyings of the planes written
  // for the deferred pass (never both).
  const bool gouraud = in.colors && in.colors->varyings;
  const float* varyings = gouraud ? in.colors->varyings : in.planes ? in.varyings : nullptr;
  const int stride = varyings ? gouraud ? in.colors->stride : in.stride : 0;
  // Word offsets: below 2^31 (see gather_clip_vertices).
  HWY_ALIGN std::int32_t screen[3][max_lanes], at[3][max_lanes];
  for (int k = 0; k < 3; ++k) {
    const auto vertex = hn::IfThenElse(hn::Lt(v[k], count), v[k], hn::Add(v[k], delta));
    hn::Store(hn::ShiftLeft<2>(vertex), di, screen[k]);
    hn::Store(hn::Mul(vertex, hn::Set(di, stride)), di, at[k]);
  }
  // Read back by loads, off the shuffle units the group's setup needs (a
  // store forwarded to a load costs time here, but nothing waits on a prefetch).
  KeepInMemory(screen), KeepInMemory(at);
  for (int k = 0; k < 3; ++k)
    for (std::size_t l = 0; l < lanes; ++l) hwy::Prefetch(in.screen + screen[k][l]);
  if (stride == 0) return;
  for (int k = 0; k < 3; ++k)
    for (std::size_t l = 0; l < lanes; ++l) hwy::Prefetch(varyings + at[k][l]);
}

// Flat shading's packed color of triangle t (its face's color for its side).
HWY_INLINE std::uint32_t FlatColor(const RasterColors& colors, const BinnedTriangle& t) {
  const bool back = colors.two_sided && !t.front();
  const float* f = colors.faces + std::size_t{t.source()} * (colors.two_sided ? 6 : 3) + (back ? 3 : 0);
  std::uint32_t flat = 0;
  for (int c = 0; c < 3; ++c) {
    const float clamped = f[c] > 0.0f ? (f[c] < 1.0f ? f[c] : 1.0f) : 0.0f;
    flat |= static_cast<std::uint32_t>(static_cast<int>(clamped * 255.0f + 0.5f)) << (8 * c);
  }
  return flat;
}

std::size_t RasterizeSamples(const RasterInput& in, const RasterSamples& samples, std::size_t begin, std::size_t end,
                             std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count) {
  const D df;
  const std::size_t lanes = hn::Lanes(df);
  drawn_count = 0;
  const int count = samples.count;
  BoxSamples box_samples;
  RasterGroup g[4];
  RasterInput sample_in[4];
  for (int s = 0; s < count; ++s) {
    sample_in[s] = in;
    sample_in[s].shift_x = samples.shift_x[s], sample_in[s].shift_y = samples.shift_y[s];
    if (in.colors && in.colors->varyings) sample_in[s].colors = &samples.colors[s];
  }
  HWY_ALIGN BinnedTriangle tail[max_lanes];
  const RasterColors* colors = in.colors;
  // The first triangle too large for the kernel (a bin of large triangles
  // comes here once for each): told before any group is set up.
  if (begin < end && TooLarge(in, in.triangles[begin])) return begin;
  // The bin's records, streamed from memory: the first four groups' now, then
  // each group's four groups ahead.
  constexpr std::size_t per_line = 64 / sizeof(BinnedTriangle);
  for (std::size_t k = begin; k < std::min(end, begin + 4 * lanes); k += per_line) hwy::Prefetch(in.triangles + k);
  for (std::size_t first = begin; first < end; first += lanes) {
    const std::size_t m = std::min(lanes, end - first);
    const BinnedTriangle* tris = in.triangles + first;
    if (m < lanes) {  // the last group: padded with copies of its last triangle
      std::copy_n(tris, m, tail);
      std::fill(tail + m, tail + lanes, tris[m - 1]);
      tris = tail;
    }
    // The records four groups on, and the vertices of the next group
    // (scattered), fetched while this one draws.
    for (std::size_t k = first + 4 * lanes; k < std::min(end, first + 5 * lanes); k += per_line)
      hwy::Prefetch(in.triangles + k);
    if (first + lanes < end) PrefetchVertices(in, in.triangles + first + lanes, std::min(lanes, end - first - lanes));
    // Multisampling draws every triangle by sample stamps, small boxes too:
    // StampSamples draws all 4 samples at once, where SmallBoxes and
    // DrawSamples would draw each sample in turn.
    SetupGroup(sample_in[0], tris, g[0], count == 1 ? &box_samples : nullptr);
    for (int s = 1; s < count; ++s)
      ShiftGroup(sample_in[s], g[0], samples.shift_x[s] - samples.shift_x[0], samples.shift_y[s] - samples.shift_y[0],
                 g[s]);
    if (count > 1) GatherSamples(sample_in, g);
    std::uint64_t drew_lanes = 0;  // and each one's id
    HWY_ALIGN std::uint32_t lane_ids[max_lanes];
    std::uint64_t small = 0;  // lanes drawn by DrawSmallRun
    if (count == 1) {
      const hn::RebindToSigned<D> di;
      std::uint8_t bytes[8] = {};
      hn::StoreMaskBits(di, hn::Eq(hn::Load(di, g[0].code), hn::Set(di, 3)), bytes);
      std::memcpy(&small, bytes, sizeof small);
    }
    for (std::uint64_t visit = LanesToVisit(g[0], count > 1, samples.target, m); visit;) {
      const auto l = static_cast<std::size_t>(std::countr_zero(visit));
      // Too large in one sample is too large in all: the box's span is the same.
      if (g[0].code[l] == 2) {
        if (in.planes && drew_lanes) WritePlanes(in, g[0], tris, drew_lanes, lane_ids);
        return first + l;
      }
      std::uint64_t lanes_drew = 0;
      if (small >> l & 1) {
        // The small boxes from l up to the next lane that is drawn otherwise.
        const std::uint64_t others = visit & ~small;
        const std::uint64_t run = visit & small & (others ? (others & -others) - 1 : ~std::uint64_t{0});
        HWY_ALIGN std::uint32_t value[max_lanes];
        for (std::uint64_t bits = run; bits; bits &= bits - 1) {
          const int k = std::countr_zero(bits);
          value[k] = colors && !colors->varyings ? FlatColor(*colors, tris[k]) : 0;
        }
        lanes_drew = DrawSmallRun(in, samples.target, tris, g[0], box_samples, run, value, !colors,
                                  first_id + static_cast<std::uint32_t>(drawn_count));
        visit &= ~run;
      } else {
        visit &= visit - 1;
        const auto id = first_id + static_cast<std::uint32_t>(drawn_count);
        g[0].flat[l] = colors && !colors->varyings ? FlatColor(*colors, tris[l]) : 0;
        ColorPlanes(in, tris, g[0]);
        if (count == 1 ? StampTriangle(in, samples.target, g[0], l, id)
                       : StampSamples(sample_in, samples.target, g[0], l, id))
          lanes_drew = std::uint64_t{1} << l;
      }
      for (; lanes_drew; lanes_drew &= lanes_drew - 1) {
        const auto k = static_cast<std::size_t>(std::countr_zero(lanes_drew));
        drew_lanes |= std::uint64_t{1} << k;
        lane_ids[k] = first_id + static_cast<std::uint32_t>(drawn_count);
        // Writing colors, the caller reads no more than the index.
        if (colors)
          drawn[drawn_count++].index = static_cast<std::uint32_t>(first + k);
        else
          drawn[drawn_count++] = {static_cast<std::uint32_t>(first + k),
                                  g[0].fx0[k],
                                  g[0].fy0[k],
                                  g[0].a1[k],
                                  g[0].b1[k],
                                  g[0].a2[k],
                                  g[0].b2[k]};
      }
    }
    if (in.planes && drew_lanes) WritePlanes(in, g[0], tris, drew_lanes, lane_ids);
  }
  return end;
}

bool SamePlacesOf(const std::int32_t* places, int m) {
#if HWY_TARGET <= HWY_AVX3
  if (FastConflicts()) return SamePlaces(places, m);
#endif
  std::bitset<raster_tile_size * raster_tile_size> seen;
  for (int i = 0; i < m; ++i) {
    if (seen[static_cast<std::size_t>(places[i])]) return true;
    seen.set(static_cast<std::size_t>(places[i]));
  }
  return false;
}

std::size_t RasterizeTriangles(const RasterInput& in, const RasterTarget& out, std::size_t begin, std::size_t end,
                               std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count) {
  RasterSamples one;
  one.target = out;
  one.shift_x[0] = in.shift_x, one.shift_y[0] = in.shift_y;
  if (in.colors) one.colors[0] = *in.colors;
  return RasterizeSamples(in, one, begin, end, first_id, drawn, drawn_count);
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(RasterizeTriangles);
HWY_EXPORT(RasterizeSamples);
HWY_EXPORT(SamePlacesOf);

bool same_places(const std::int32_t* places, int m) { return HWY_DYNAMIC_DISPATCH(SamePlacesOf)(places, m); }

std::size_t rasterize_triangles(const RasterInput& in, const RasterSamples& samples, std::size_t begin, std::size_t end,
                                std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count) {
  return HWY_DYNAMIC_DISPATCH(RasterizeSamples)(in, samples, begin, end, first_id, drawn, drawn_count);
}

std::size_t rasterize_triangles(const RasterInput& in, const RasterTarget& out, std::size_t begin, std::size_t end,
                                std::uint32_t first_id, RasterDrawn* drawn, std::size_t& drawn_count) {
  return HWY_DYNAMIC_DISPATCH(RasterizeTriangles)(in, out, begin, end, first_id, drawn, drawn_count);
}

}  // namespace glint
#endif  // HWY_ONCE
