// The large-triangle kernel, beside its scalar definition
// (rasterize_large_scalar, in kernels.hpp).
// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels/raster_large.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "render/kernels/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {

// Each row of stamps' run (rows v_first, v_first + rows, ... of the tile,
// `count` of them): from each edge's crossings of the row, its stamps that
// no edge leaves wholly outside (E + high >= 0 for each, for some sample),
// with a pixel of slack each way, and those wholly inside every edge (E +
// low >= 0 for each, for every sample), with a pixel of slack inward. The
// crossings are made in floats, the rows side by side, from each row's E at
// the tile's first column (exact, in 64 bits): their error is far below the
// slack where they fall near the tile, and leaves the far ones far. A row
// that no stamp reaches has its run's last before its first.
struct RowRuns {
  static constexpr int max_rows = raster_tile_size + 16;
  HWY_ALIGN std::int32_t first[max_rows], last[max_rows], inner_first[max_rows], inner_last[max_rows];
};
HWY_INLINE void SetRowRuns(const LargeTriangle& t, const std::int64_t low[3], const std::int64_t high[3], int u0,
                           int u1, int v_first, int rows, int count, int sw, RowRuns& runs) {
  const hn::CappedTag<float, 16> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VI = hn::Vec<decltype(di)>;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const int padded = (count + lanes - 1) / lanes * lanes;
  HWY_ALIGN float outer[3][RowRuns::max_rows], inner[3][RowRuns::max_rows];
  for (int k = 0; k < 3; ++k) {
    std::int64_t e = t.ec[k] + t.ea[k] * t.tx0 + t.eb[k] * (t.ty0 + v_first);  // E at the row's u = 0
    const std::int64_t step = t.eb[k] * rows;
    for (int n = 0; n < padded; ++n, e += step)
      outer[k][n] = static_cast<float>(e + high[k]), inner[k][n] = static_cast<float>(e + low[k]);
  }
  const VI none = hn::Set(di, -(1 << 20)), one = hn::Set(di, 1);
  const auto far = hn::Set(df, 1e7f);
  for (int n = 0; n < padded; n += lanes) {
    VI first = hn::Set(di, u0 & ~(sw - 1)), last = hn::Set(di, u1), in_first = first, in_last = last;
    for (int k = 0; k < 3; ++k) {
      const auto o = hn::Load(df, outer[k] + n), i = hn::Load(df, inner[k] + n);
      if (t.ea[k] == 0) {  // the same along the row: all or nothing
        last = hn::IfThenElse(hn::RebindMask(di, hn::Lt(o, hn::Zero(df))), none, last);
        in_last = hn::IfThenElse(hn::RebindMask(di, hn::Lt(i, hn::Zero(df))), none, in_last);
        continue;
      }
      // E + high >= 0 where u >= -(E + high) / ea (ea > 0), or u <= (E + high) / -ea
      // (ea < 0); E + low >= 0 likewise.
      const auto scale = hn::Set(df, static_cast<float>(-1.0 / static_cast<double>(t.ea[k])));
      const auto uo = hn::Min(hn::Max(hn::Mul(o, scale), hn::Neg(far)), far);
      const auto ui = hn::Min(hn::Max(hn::Mul(i, scale), hn::Neg(far)), far);
      if (t.ea[k] > 0) {
        first = hn::Max(first, hn::And(hn::Sub(hn::ConvertTo(di, hn::Floor(uo)), one), hn::Set(di, ~(sw - 1))));
        in_first = hn::Max(in_first, hn::Add(hn::ConvertTo(di, hn::Ceil(ui)), one));
      } else {
        last = hn::Min(last, hn::Add(hn::ConvertTo(di, hn::Ceil(uo)), one));
        in_last = hn::Min(in_last, hn::Sub(hn::ConvertTo(di, hn::Floor(ui)), one));
      }
    }
    hn::Store(first, di, runs.first + n), hn::Store(last, di, runs.last + n);
    hn::Store(in_first, di, runs.inner_first + n), hn::Store(in_last, di, runs.inner_last + n);
  }
}

// rasterize_large_scalar, a stamp at a time: each edge's value at the
// stamp's first pixel in 64 bits decides whether the stamp is inside it,
// outside, or crossed, and only a crossed edge is tested lane by lane: in 32
// bits where its steps across the stamp fit them, else lane by lane in
// scalar 64 bits. One sample: a stamp is a 4 x 4 block, or the rows of one
// that fill a vector. Several (kSamples, the samples k where drawn[k], t[k]
// set up for each one's window): a sample stamp (SampleStamp) into the
// samples' buffers, each lane with its sample's edge constants (one
// sample's plus a difference) and vertex 0.
template <bool kSamples>
HWY_INLINE bool DrawLarge(const LargeTriangle* ts, const bool* drawn_in, const RasterTarget& out) {
  const StampTag di;
  const hn::Rebind<float, StampTag> df;
  const StampShape stamp = Stamp();
  const SampleStampShape sample_stamp = SampleStamp();
  const int sw = kSamples ? sample_stamp.pixels : stamp.width, rows = kSamples ? 1 : stamp.rows;
  const int samples = kSamples ? sample_stamp.samples : 1, lanes = static_cast<int>(hn::Lanes(di));
  // Each lane's pixel in the stamp, and its sample (with several).
  const StampInt lx = kSamples ? hn::ShiftRightSame(hn::Iota(di, 0), sample_stamp.sample_shift) : LanesOf(stamp).lx;
  const StampInt ly = kSamples ? hn::Zero(di) : LanesOf(stamp).ly;
  const auto lane_x = [&](int l) { return kSamples ? l >> sample_stamp.sample_shift : l & (sw - 1); };
  const auto lane_y = [&](int l) { return kSamples ? 0 : l >> stamp.width_shift; };
  const auto lane_sample = [&](int l) { return kSamples ? l & (samples - 1) : 0; };
  int f = 0;  // the first drawn sample: what the samples share is read from it
  if constexpr (kSamples)
    while (f < max_raster_samples - 1 && !drawn_in[f]) ++f;
  const LargeTriangle& t = ts[f];
  // The samples' boxes together, and what differs by sample: drawn (-1) or
  // not, edge constants less t's, vertex 0.
  int i0 = t.i0, i1 = t.i1, j0 = t.j0, j1 = t.j1;
  HWY_ALIGN std::int32_t on[max_raster_samples] = {}, dc32[3][max_raster_samples] = {};
  HWY_ALIGN float x0s[max_raster_samples] = {}, y0s[max_raster_samples] = {};
  std::int64_t dc[3][max_raster_samples] = {}, dmin[3] = {}, dmax[3] = {};
  if constexpr (kSamples)
    for (int k = 0; k < max_raster_samples; ++k) {
      const bool d = drawn_in[k];
      on[k] = d ? -1 : 0;
      x0s[k] = d ? ts[k].x0 : t.x0, y0s[k] = d ? ts[k].y0 : t.y0;
      if (d)
        i0 = std::min(i0, ts[k].i0), i1 = std::max(i1, ts[k].i1), j0 = std::min(j0, ts[k].j0),
        j1 = std::max(j1, ts[k].j1);
      for (int e = 0; e < 3; ++e) {
        dc[e][k] = d ? ts[k].ec[e] - t.ec[e] : 0;
        dmin[e] = std::min(dmin[e], dc[e][k]), dmax[e] = std::max(dmax[e], dc[e][k]);
      }
    }
  // Each edge's offsets over a stamp, and their least and largest (at its corners).
  std::int64_t low[3], high[3];
  bool narrow[3];  // the offsets and a crossed stamp's values fit 32 bits
  for (int k = 0; k < 3; ++k) {
    const std::int64_t ea = t.ea[k] < 0 ? -t.ea[k] : t.ea[k], eb = t.eb[k] < 0 ? -t.eb[k] : t.eb[k];
    narrow[k] = 3 * (ea + eb) + std::max(-dmin[k], dmax[k]) < (std::int64_t{1} << 30);
    for (int s = 0; s < max_raster_samples; ++s) dc32[k][s] = narrow[k] ? static_cast<std::int32_t>(dc[k][s]) : 0;
    const std::int64_t across = t.ea[k] * (sw - 1), down = t.eb[k] * (rows - 1);
    low[k] = std::min<std::int64_t>(0, across) + std::min<std::int64_t>(0, down) + dmin[k];
    high[k] = std::max<std::int64_t>(0, across) + std::max<std::int64_t>(0, down) + dmax[k];
  }
  const StampFloat z0 = hn::Set(df, t.z0), za = hn::Set(df, t.za), zb = hn::Set(df, t.zb);
  // A stamp's depths rise or fall along its rows and columns as the planes
  // do (each step below is monotonic), so where every lane of a 4 x 4 stamp
  // passes, the block's largest depth is its lane at the corner where za and
  // zb lead: where no product or sum can overflow to make NaNs.
  const bool by_corner = !kSamples && lanes == 16 && std::fabs(t.za) < 1e20f && std::fabs(t.zb) < 1e20f &&
                         std::fabs(t.z0) < 1e12f && std::fabs(t.x0) < 1e12f && std::fabs(t.y0) < 1e12f;
  const StampInt corner = hn::Set(di, (t.zb >= 0.0f ? 12 : 0) + (t.za >= 0.0f ? 3 : 0));
  const StampFloat zero = hn::Zero(df), one = hn::Set(df, 1.0f), scale = hn::Set(df, formats::depth_scale),
                   half = hn::Set(df, 0.5f);
  const StampInt value = hn::Set(di, static_cast<std::int32_t>(t.value));
  const int u0 = i0 - t.tx0, u1 = i1 - t.tx0, v0 = j0 - t.ty0, v1 = j1 - t.ty0;
  // Multisampling: the blocks this triangle drew in, their largest depths
  // (over the samples) set at the end. One sample sets each as it draws.
  std::uint64_t drew[raster_tile_size * raster_tile_size / 16 / 64] = {};
  bool any = false;
  const int v_first = v0 & ~(rows - 1);
  RowRuns runs;
  SetRowRuns(t, low, high, u0, u1, v_first, rows, (v1 - v_first) / rows + 1, sw, runs);
  for (int first = 0; first < (kSamples ? max_raster_samples : 1); first += samples) {
    const auto drawing = kSamples ? hn::Ne(PerSample(di, on, first), hn::Zero(di)) : hn::Eq(lx, lx);
    if (hn::AllFalse(di, drawing)) continue;
    StampInt off[3];
    for (int k = 0; k < 3; ++k)
      off[k] = narrow[k] ? hn::Add(hn::Add(hn::Mul(lx, hn::Set(di, static_cast<std::int32_t>(t.ea[k]))),
                                           hn::Mul(ly, hn::Set(di, static_cast<std::int32_t>(t.eb[k])))),
                                   kSamples ? PerSample(di, dc32[k], first) : hn::Zero(di))
                         : hn::Zero(di);
    const StampFloat x0 = kSamples ? PerSample(df, x0s, first) : hn::Set(df, t.x0);
    const StampFloat y0 = kSamples ? PerSample(df, y0s, first) : hn::Set(df, t.y0);
    for (int v = v_first; v <= v1; v += rows) {
      const StampInt jl = hn::Add(hn::Set(di, v), ly);
      const auto rows_in = hn::And(drawing, hn::And(hn::Gt(jl, hn::Set(di, v0 - 1)), hn::Lt(jl, hn::Set(di, v1 + 1))));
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
      // The stamps outside the row's run are not visited, the test below
      // decides the rest; inside its inner run that test is skipped.
      const int n = (v - v_first) / rows;
      const int u_first = runs.first[n], u_last = runs.last[n], inner_first = runs.inner_first[n],
                inner_last = runs.inner_last[n];
      for (int u = u_first; u <= u_last; u += sw) {
        const int block = tile_index(u, v & ~3) >> 4;
        if (out.block_max[block] <= t.zmin) continue;
        const std::int64_t i = t.tx0 + u, j = t.ty0 + v;
        auto inside = rows_in;
        if (u < u0 || u + sw - 1 > u1) {
          const StampInt il = hn::Add(hn::Set(di, u), lx);
          inside = hn::And(inside, hn::And(hn::Gt(il, hn::Set(di, u0 - 1)), hn::Lt(il, hn::Set(di, u1 + 1))));
        }
        bool outside = false;
        const bool inner = u >= inner_first && u <= inner_last;
        for (int k = 0; k < 3 && !outside && !inner; ++k) {
          const std::int64_t e = t.ec[k] + t.ea[k] * i + t.eb[k] * j;
          if (e + low[k] >= 0) continue;  // the whole stamp inside this edge
          outside = e + high[k] < 0;
          if (narrow[k]) {  // crossed: here |e| is below 2^30, and so is each sum
            inside =
                hn::And(inside, hn::Gt(hn::Add(hn::Set(di, static_cast<std::int32_t>(e)), off[k]), hn::Set(di, -1)));
            continue;
          }
          std::uint64_t bits = 0;
          for (int l = 0; l < lanes; ++l)
            bits |= std::uint64_t{e + t.ea[k] * lane_x(l) + t.eb[k] * lane_y(l) + dc[k][first + lane_sample(l)] >= 0}
                    << l;
          std::uint8_t bytes[8];
          std::memcpy(bytes, &bits, sizeof bytes);
          inside = hn::And(inside, hn::LoadMaskBits(di, bytes));
        }
        if (outside || hn::AllFalse(di, inside)) continue;
        const StampFloat fi = hn::ConvertTo(df, hn::Add(hn::Set(di, t.tx0 + u), lx));
        const StampFloat z = hn::Add(zrow, hn::Mul(za, hn::Sub(fi, x0)));
        const StampInt d = ConvertInRange(di, hn::Add(hn::Mul(hn::Min(hn::Max(z, zero), one), scale), half));
        // Depths are below 2^24 and compare alike as signed integers.
        const int at = kSamples ? sample_index(tile_index(u, v), first) : tile_index(u, v);
        std::int32_t* dp = reinterpret_cast<std::int32_t*>(out.depth) + at;
        std::int32_t* ip = reinterpret_cast<std::int32_t*>(out.ids) + at;
        const StampInt old = hn::Load(di, dp);
        const auto pass = hn::And(inside, hn::Lt(d, old));  // GL_LESS
        if (hn::AllFalse(di, pass)) continue;
        const StampInt now = hn::IfThenElse(pass, d, old);
        hn::Store(now, di, dp);
        StampInt written = value;
        if (t.planes) {
          const StampFloat dI = hn::Sub(fi, hn::Set(df, t.planes[0]));
          const auto at_pixel = [&](const float* p, StampFloat dj_term) {
            return hn::Add(hn::Add(hn::Set(df, p[0]), hn::Mul(hn::Set(df, p[1]), dI)), dj_term);
          };
          const StampFloat inv = hn::Div(one, at_pixel(t.planes + 2, row_terms[0]));
          StampInt rgb = hn::Zero(di);
          for (int c = 0; c < 3; ++c) {
            const float* pa = t.planes + 5 + 3 * (t.offset + c);
            StampFloat color = hn::Mul(at_pixel(pa, row_terms[1 + c]), inv);
            if (t.secondary) color = hn::Add(color, hn::Mul(at_pixel(pa + 9, row_terms[4 + c]), inv));
            rgb = hn::Or(rgb, hn::ShiftLeftSame(ToByte(df, color), 8 * c));
          }
          written = rgb;
        }
        hn::Store(hn::IfThenElse(pass, written, hn::Load(di, ip)), di, ip);
        if constexpr (kSamples) {
          drew[block >> 6] |= std::uint64_t{1} << (block & 63);
        } else {
          // The block's largest depth now: a stamp of 16 holds the whole
          // block, else it is read. (A later stamp of the block skipped by
          // it could not pass: every depth of the block is then nearer.)
          out.block_max[block] =
              lanes < 16
                  ? BlockMax(out.depth, block)
                  : static_cast<std::uint32_t>(hn::GetLane(by_corner && hn::AllTrue(di, pass)
                                                               ? hn::TableLookupLanes(d, hn::IndicesFromVec(di, corner))
                                                               : hn::MaxOfLanes(di, now)));
          any = true;
        }
      }
    }
  }
  return kSamples ? SetDrawnBlocks(drew, out, kSamples) : any;
}

bool RasterizeLarge(const LargeTriangle& t, const RasterTarget& out) {
  const bool drawn = true;
  return DrawLarge<false>(&t, &drawn, out);
}

bool RasterizeLargeSamples(const LargeTriangle* ts, const bool* drawn, const RasterTarget& out) {
  return DrawLarge<true>(ts, drawn, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(RasterizeLarge);
HWY_EXPORT(RasterizeLargeSamples);

bool rasterize_large(const LargeTriangle& t, const RasterTarget& out) {
  return HWY_DYNAMIC_DISPATCH(RasterizeLarge)(t, out);
}

bool rasterize_large_samples(const LargeTriangle t[max_raster_samples], const bool drawn[max_raster_samples],
                             const RasterTarget& out) {
  return HWY_DYNAMIC_DISPATCH(RasterizeLargeSamples)(t, drawn, out);
}

// The scalar definition.
bool rasterize_large_scalar(const LargeTriangle& t, const RasterTarget& out) noexcept {
  std::uint32_t before[raster_tile_size * raster_tile_size / 16];
  std::copy(out.block_max, out.block_max + std::size(before), before);
  bool any = false;
  for (int j = t.j0; j <= t.j1; ++j) {
    std::int64_t e[3];
    for (int k = 0; k < 3; ++k) e[k] = t.ea[k] * t.i0 + t.eb[k] * j + t.ec[k];
    const float zrow = t.z0 + t.zb * (float(j) - t.y0);
    for (int i = t.i0; i <= t.i1; ++i, e[0] += t.ea[0], e[1] += t.ea[1], e[2] += t.ea[2]) {
      const int p = tile_index(i - t.tx0, j - t.ty0);
      if ((e[0] | e[1] | e[2]) < 0 || before[p >> 4] <= t.zmin) continue;
      const float z = zrow + t.za * (float(i) - t.x0);
      const float clamped = z > 0.0f ? (z < 1.0f ? z : 1.0f) : 0.0f;
      const auto depth = static_cast<std::uint32_t>(clamped * formats::depth_scale + 0.5f);
      if (depth < out.depth[p]) {  // GL_LESS
        out.depth[p] = depth;
        std::uint32_t value = t.value;
        if (t.planes) {
          float c[3];
          plane_color(t.planes, t.offset, t.secondary, i, j, c);
          value = std::uint32_t{to_byte(c[0])} | std::uint32_t{to_byte(c[1])} << 8 | std::uint32_t{to_byte(c[2])} << 16;
        }
        out.ids[p] = value;
        any = true;
      }
    }
  }
  if (any)
    for (int by = (t.j0 - t.ty0) >> 2; by <= (t.j1 - t.ty0) >> 2; ++by)
      for (int bx = (t.i0 - t.tx0) >> 2; bx <= (t.i1 - t.tx0) >> 2; ++bx) {
        const int b = by * (raster_tile_size / 4) + bx;
        out.block_max[b] = *std::max_element(out.depth + 16 * b, out.depth + 16 * b + 16);
      }
  return any;
}

}  // namespace glint
#endif  // HWY_ONCE
