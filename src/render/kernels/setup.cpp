// The setup kernel: area, box and fill rule of a vector of triangles at once.
// Its scalar definition is the pipeline's setup (render/setup.cpp).
// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels/setup.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "render/kernels/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {

// Whether a sample of a box of at most 2 x 2 samples (i_lo..i_hi by
// j_lo..j_hi) is inside triangle x, y (of the signed area given), taken
// counter-clockwise, by the rasterizer's edge functions and fill rule: each
// edge function at the box's first sample, less 1 where the edge is not the
// triangle's own (inside where all three are >= 0), then one sample right
// (-dy 256) or up (dx 256).
// Integers throughout: exact in double below 2^53 and in 32 bits where the
// caller keeps them below 2^31.
template <class DT, class VT = hn::Vec<DT>>
HWY_INLINE auto TinyCovered(DT d, const VT x[3], const VT y[3], VT area, VT i_lo, VT i_hi, VT j_lo, VT j_hi) {
  const VT zero = hn::Zero(d), one = hn::Set(d, 1), step = hn::Set(d, formats::subpixel_units);
  const auto cw = hn::Lt(area, zero);
  const VT X[3] = {x[0], hn::IfThenElse(cw, x[2], x[1]), hn::IfThenElse(cw, x[1], x[2])};
  const VT Y[3] = {y[0], hn::IfThenElse(cw, y[2], y[1]), hn::IfThenElse(cw, y[1], y[2])};
  const VT px = hn::Mul(i_lo, step), py = hn::Mul(j_lo, step);
  VT e[3], right[3], up[3];
  for (int k = 0; k < 3; ++k) {
    const int a = k, b = (k + 1) % 3;
    const VT dx = hn::Sub(X[b], X[a]), dy = hn::Sub(Y[b], Y[a]);
    const auto owns_edge = hn::Or(hn::Lt(dy, zero), hn::And(hn::Eq(dy, zero), hn::Gt(dx, zero)));
    e[k] = hn::Sub(hn::Sub(hn::Mul(dx, hn::Sub(py, Y[a])), hn::Mul(dy, hn::Sub(px, X[a]))),
                   hn::IfThenZeroElse(owns_edge, one));
    right[k] = hn::Mul(hn::Neg(dy), step), up[k] = hn::Mul(dx, step);
  }
  const auto second_i = hn::Lt(i_lo, i_hi), second_j = hn::Lt(j_lo, j_hi);
  auto covered = hn::Not(hn::Lt(hn::Min(e[0], hn::Min(e[1], e[2])), zero));
  for (int s = 1; s < 4; ++s) {
    VT at[3];
    for (int k = 0; k < 3; ++k) {
      at[k] = (s & 1) ? hn::Add(e[k], right[k]) : e[k];
      if (s & 2) at[k] = hn::Add(at[k], up[k]);
    }
    auto inside = hn::Not(hn::Lt(hn::Min(at[0], hn::Min(at[1], at[2])), zero));
    if (s & 1) inside = hn::And(inside, second_i);
    if (s & 2) inside = hn::And(inside, second_j);
    covered = hn::Or(covered, inside);
  }
  return covered;
}

// Appends the kept lanes' records (vertices, info), tiles and boxes to out at kept.
template <class DI, class VI = hn::Vec<DI>, class M>
HWY_INLINE void StoreKept(DI di, M keep, const VI v[3], VI info, VI tile, VI i_lo, VI i_hi, VI j_lo, VI j_hi,
                          const SetupOutput& out, std::size_t& kept) {
  hn::StoreInterleaved4(hn::Compress(v[0], keep), hn::Compress(v[1], keep), hn::Compress(v[2], keep),
                        hn::Compress(info, keep), di, reinterpret_cast<std::int32_t*>(out.triangles) + 4 * kept);
  hn::StoreU(hn::Compress(tile, keep), di, out.tile + kept);
  hn::StoreU(hn::Compress(i_lo, keep), di, out.i_lo + kept);
  hn::StoreU(hn::Compress(i_hi, keep), di, out.i_hi + kept);
  hn::StoreU(hn::Compress(j_lo, keep), di, out.j_lo + kept);
  hn::StoreU(hn::Compress(j_hi, keep), di, out.j_hi + kept);
  kept += hn::CountTrue(di, keep);
}

#if HWY_TARGET != HWY_SCALAR
// Setup of a whole vector of 32-bit lanes of triangles from t, in 32-bit
// integers, where every one is small: coordinates below 2^24 and a box at
// most 2^13 (32 pixels) a side, so that every product and sum below is
// below 2^31 and each triangle gets what the double path below gives it.
// Returns 1 when done, 0 (nothing written) where some triangle is not
// small, -1 at an index past the vertices (out.past set).
HWY_INLINE int SetupSmall(const SetupInput& in, std::size_t t, const SetupOutput& out, std::size_t& kept) {
  const hn::ScalableTag<std::int32_t> di;
  using VI = hn::Vec<decltype(di)>;
  const hn::RebindToUnsigned<decltype(di)> du;
  const hn::Repartition<std::int64_t, decltype(di)> dl;
  const hn::Half<decltype(di)> dh;
  const VI zero = hn::Zero(di), one = hn::Set(di, 1), two = hn::Set(di, 2);
  VI v[3];
  hn::LoadInterleaved3(di, reinterpret_cast<const std::int32_t*>(in.indices) + 3 * t, v[0], v[1], v[2]);
  // Indices are read as signed: those of 2^31 and more are negative.
  const VI last_vertex = hn::Set(di, static_cast<std::int32_t>(in.vertices) - 1);
  const auto outside = [&](VI i) { return hn::Or(hn::Lt(i, zero), hn::Gt(i, last_vertex)); };
  const auto past = hn::Or(outside(v[0]), hn::Or(outside(v[1]), outside(v[2])));
  if (!hn::AllFalse(di, past)) {
    *out.past = t + static_cast<std::size_t>(hn::FindFirstTrue(di, past));
    return -1;
  }
  const auto* screen_xy = reinterpret_cast<const std::int64_t*>(in.screen);
  const VI base = hn::Set(di, static_cast<std::int32_t>(in.base));
  // Below 2^24 in magnitude: x + 2^24 - 1 in [0, 2^25 - 2] (the outside marker is not).
  const auto in_range = [&](VI c) {
    return hn::Lt(hn::BitCast(du, hn::Add(c, hn::Set(di, (1 << 24) - 1))), hn::Set(du, (1u << 25) - 1));
  };
  VI x[3], y[3];
  auto small = hn::Eq(zero, zero);
#if HWY_TARGET <= HWY_AVX3
  // Each vertex's word offset in screen fits 32 bits.
  const bool words = (std::size_t{in.base} + in.vertices) * 4 < (std::size_t{1} << 31);
#endif
  for (int k = 0; k < 3; ++k) {
    v[k] = hn::Add(v[k], base);
#if HWY_TARGET <= HWY_AVX3
    if (words) {  // the vertices' screen records loaded and transposed (LoadFours)
      HWY_ALIGN std::int32_t word[16];
      hn::Store(hn::ShiftLeft<2>(v[k]), di, word);
      __m512 xyzw[4];
      LoadFours(reinterpret_cast<const float*>(in.screen), word, xyzw);
      using VF = hn::Vec<hn::RebindToFloat<decltype(di)>>;
      x[k] = hn::BitCast(di, VF{xyzw[0]}), y[k] = hn::BitCast(di, VF{xyzw[1]});
    } else
#endif
    {
      // x and y in one 64-bit lane: y << 32 | x.
      const auto pair = [&](auto half) {
        return hn::BitCast(di, hn::GatherIndex(dl, screen_xy, hn::ShiftLeft<1>(hn::PromoteTo(dl, half))));
      };
      const VI lo = pair(hn::LowerHalf(dh, v[k])), hi = pair(hn::UpperHalf(dh, v[k]));
      x[k] = hn::ConcatEven(di, hi, lo), y[k] = hn::ConcatOdd(di, hi, lo);
    }
    small = hn::And(small, hn::RebindMask(di, hn::And(in_range(x[k]), in_range(y[k]))));
  }
  const VI min_x = hn::Min(x[0], hn::Min(x[1], x[2])), max_x = hn::Max(x[0], hn::Max(x[1], x[2]));
  const VI min_y = hn::Min(y[0], hn::Min(y[1], y[2])), max_y = hn::Max(y[0], hn::Max(y[1], y[2]));
  const VI span = hn::Set(di, 1 << 13);
  small = hn::And(small,
                  hn::And(hn::Not(hn::Gt(hn::Sub(max_x, min_x), span)), hn::Not(hn::Gt(hn::Sub(max_y, min_y), span))));
  if (!hn::AllTrue(di, small)) return 0;
  const VI area =
      hn::Sub(hn::Mul(hn::Sub(x[1], x[0]), hn::Sub(y[2], y[0])), hn::Mul(hn::Sub(x[2], x[0]), hn::Sub(y[1], y[0])));
  // ceil(a / 256) = (a + 255) >> 8 and floor(a / 256) = a >> 8, arithmetic shifts.
  const VI margin = hn::Set(di, in.margin), round_up = hn::Set(di, formats::subpixel_units - 1);
  const VI i_lo = hn::Max(hn::ShiftRight<8>(hn::Add(hn::Sub(min_x, margin), round_up)), zero);
  const VI i_hi = hn::Min(hn::ShiftRight<8>(hn::Add(max_x, margin)), hn::Set(di, in.width - 1));
  const VI j_lo = hn::Max(hn::ShiftRight<8>(hn::Add(hn::Sub(min_y, margin), round_up)), zero);
  const VI j_hi = hn::Min(hn::ShiftRight<8>(hn::Add(max_y, margin)), hn::Set(di, in.height - 1));
  auto drawn = hn::And(hn::Ne(area, zero), hn::And(hn::Not(hn::Gt(i_lo, i_hi)), hn::Not(hn::Gt(j_lo, j_hi))));
  // A box of at most 2 x 2 samples: drawn only where a sample is inside, as
  // the double path decides it.
  const auto tiny = hn::And(hn::Not(hn::Gt(hn::Sub(i_hi, i_lo), one)), hn::Not(hn::Gt(hn::Sub(j_hi, j_lo), one)));
  if (in.margin == 0 && !hn::AllFalse(di, hn::And(drawn, tiny))) {
    drawn = hn::And(drawn, hn::Or(hn::Not(tiny), TinyCovered(di, x, y, area, i_lo, i_hi, j_lo, j_hi)));
  }
  // 0 culled, 1 front, 2 back.
  const VI code = hn::IfThenElseZero(drawn, hn::IfThenElse(hn::Gt(area, zero), one, two));
  const auto keep = hn::Ne(code, zero);
  if (hn::AllFalse(di, keep)) return 1;
  const auto back = hn::Eq(code, two);
  const VI offset = hn::Add(hn::Iota(di, 0), hn::Set(di, static_cast<std::int32_t>(t)));
  const VI info = hn::Or(hn::Add(hn::Set(di, static_cast<std::int32_t>(in.first_info)),
                                 hn::Mul(offset, hn::Set(di, static_cast<std::int32_t>(in.info_step)))),
                         hn::IfThenElseZero(hn::Eq(code, one), one));
  const VI v1 = hn::IfThenElse(back, v[2], v[1]), v2 = hn::IfThenElse(back, v[1], v[2]);
  const VI tx = hn::ShiftRight<raster_tile_shift>(i_lo), ty = hn::ShiftRight<raster_tile_shift>(j_lo);
  const auto one_tile =
      hn::And(hn::Eq(tx, hn::ShiftRight<raster_tile_shift>(i_hi)), hn::Eq(ty, hn::ShiftRight<raster_tile_shift>(j_hi)));
  const VI tile =
      hn::IfThenElse(one_tile, hn::Add(hn::Mul(ty, hn::Set(di, in.tiles_x)), tx), hn::Set(di, several_tiles));
  const VI ccw[3] = {v[0], v1, v2};
  StoreKept(di, keep, ccw, info, tile, i_lo, i_hi, j_lo, j_hi, out, kept);
  return 1;
}
#endif

// Triangle setup, a vector of triangles at once, in double (snapped
// coordinates below 2^24 make every product and difference below exact),
// or where a whole vector of 32-bit lanes is small, SetupSmall.
std::size_t SetupTriangles(const SetupInput& in, std::size_t n, const SetupOutput& out) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int32_t, decltype(dd)> di;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  const std::size_t lanes = hn::Lanes(dd);
  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0);
  const VD inv_subpixel = hn::Set(dd, 1.0 / formats::subpixel_units), limit = hn::Set(dd, 16777216.0);
  const VD last_i = hn::Set(dd, in.width - 1.0), last_j = hn::Set(dd, in.height - 1.0);
  const VD margin = hn::Set(dd, static_cast<double>(in.margin));
  const VI base = hn::Set(di, static_cast<std::int32_t>(in.base));
  const hn::RebindToSigned<decltype(dd)> dl;
  const VI zero_i = hn::Zero(di), one_i = hn::Set(di, 1), two_i = hn::Set(di, 2), three_i = hn::Set(di, 3);
  // Indices are read as signed: those of 2^31 and more are negative.
  const VI last_vertex = hn::Set(di, static_cast<std::int32_t>(in.vertices) - 1);
  const auto* screen_xy = reinterpret_cast<const std::int64_t*>(in.screen);
  const auto* indices = reinterpret_cast<const std::int32_t*>(in.indices);
  std::size_t kept = 0, t = 0;
#if HWY_TARGET != HWY_SCALAR
  // Where a whole vector of 32-bit lanes is small, in 32-bit integers (twice
  // the lanes); then this path for the vectors of doubles it holds.
  const std::size_t wide = hn::Lanes(hn::ScalableTag<std::int32_t>());
  std::size_t doubles = 0;  // triangles left to this path before the next try
#endif
  for (; t + lanes <= n; t += lanes) {
    // Vertices are scattered: fetch those of a few vectors ahead.
    constexpr std::size_t ahead = 16;
    for (std::size_t k = 3 * (t + ahead); k < 3 * std::min(n, t + ahead + lanes); ++k)
      hwy::Prefetch(in.screen + 4 * (std::size_t{in.base} + in.indices[k]));
#if HWY_TARGET != HWY_SCALAR
    if (doubles == 0 && t + wide <= n) {
      for (std::size_t k = 3 * (t + ahead + lanes); k < 3 * std::min(n, t + ahead + wide); ++k)
        hwy::Prefetch(in.screen + 4 * (std::size_t{in.base} + in.indices[k]));
      const int small = SetupSmall(in, t, out, kept);
      if (small < 0) return kept;
      if (small > 0) {
        t += wide - lanes;  // and lanes more by the loop
        continue;
      }
      doubles = wide;
    }
    if (doubles) doubles -= lanes;
#endif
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
    const VD area =
        hn::Sub(hn::Mul(hn::Sub(x[1], x[0]), hn::Sub(y[2], y[0])), hn::Mul(hn::Sub(x[2], x[0]), hn::Sub(y[1], y[0])));
    const VD i_lo = hn::Max(hn::Ceil(hn::Mul(hn::Sub(hn::Min(x[0], hn::Min(x[1], x[2])), margin), inv_subpixel)), zero);
    const VD i_hi =
        hn::Min(hn::Floor(hn::Mul(hn::Add(hn::Max(x[0], hn::Max(x[1], x[2])), margin), inv_subpixel)), last_i);
    const VD j_lo = hn::Max(hn::Ceil(hn::Mul(hn::Sub(hn::Min(y[0], hn::Min(y[1], y[2])), margin), inv_subpixel)), zero);
    const VD j_hi =
        hn::Min(hn::Floor(hn::Mul(hn::Add(hn::Max(y[0], hn::Max(y[1], y[2])), margin), inv_subpixel)), last_j);
    auto drawn = hn::And(hn::Ne(area, zero), hn::And(hn::Le(i_lo, i_hi), hn::Le(j_lo, j_hi)));
    // A box of at most 2 x 2 samples: drawn only where a sample is inside, by
    // the rasterizer's edge functions and fill rule.
    const auto tiny = hn::And(hn::Le(hn::Sub(i_hi, i_lo), one), hn::Le(hn::Sub(j_hi, j_lo), one));
    if (in.margin == 0 && !hn::AllFalse(dd, hn::And(drawn, tiny))) {
      drawn = hn::And(drawn, hn::Or(hn::Not(tiny), TinyCovered(dd, x, y, area, i_lo, i_hi, j_lo, j_hi)));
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
    const VI ccw[3] = {v[0], v1, v2};
    StoreKept(di, keep, ccw, hn::IfThenElse(open, offset, info), tile, lo_i, hi_i, lo_j, hi_j, out, kept);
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

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(SetupTriangles);

std::size_t setup_triangles(const SetupInput& in, std::size_t n, const SetupOutput& out) {
  return HWY_DYNAMIC_DISPATCH(SetupTriangles)(in, n, out);
}

}  // namespace glint
#endif  // HWY_ONCE
