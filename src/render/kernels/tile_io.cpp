// A tile's buffers in and out: the deferred pass's interpolation of
// position and normal, a tile's colors to the image, and multisampling's
// sorting of a tile's samples (beside their scalar definitions,
// write_tile_colors_scalar and classify_samples_scalar in kernels.hpp).
// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels/tile_io.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "render/kernels/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {

std::size_t InterpolateTile(const InterpolateInput& in, float* const out[], std::int32_t* pixels) {
  // A 4 x 4 block is 16 consecutive pixels: lane l at (l % 4, l / 4).
  const hn::CappedTag<float, 16> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VF = hn::Vec<decltype(df)>;
  const int lanes = static_cast<int>(hn::Lanes(df));
  // Vectors with more runs of triangles than this gather each lane's planes
  // (on targets with 8 lanes or more): beyond about 3 triangles in 8 pixels,
  // the gathers cost less than a pass for each triangle.
  const std::size_t gather_past = lanes >= 8 ? std::size_t(lanes) * 3 / 8 : std::size_t(lanes);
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
      // broadcast, for its lanes; many: each lane's gathered. Candidates are
      // the covered lanes that start a run of one triangle along a row; a run
      // of a triangle already done is skipped. (No mask feeds the next
      // triangle's address: the loop runs ahead.)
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
      if (hn::CountTrue(di, starts) > gather_past) {
        // Many triangles here: each lane's planes gathered (uncovered lanes
        // read triangle 0's), in the same arithmetic; two floats a 64-bit
        // lane (half the lanes to gather), the last one alone.
        const auto first = hn::Mul(hn::IfThenElseZero(covered, id), hn::Set(di, static_cast<std::int32_t>(in.stride)));
        const auto at = [&](int o) { return hn::GatherIndex(df, in.triangles, hn::Add(first, hn::Set(di, o))); };
        HWY_ALIGN float planes[5 + 3 * interpolated][16];
        const auto pairs = PairIndexOf(df, first);
        for (int o = 0; o + 1 < 5 + 3 * interpolated; o += 2) {
          VF even, odd;
          GatherPair(df, in.triangles, pairs, o, even, odd);
          hn::Store(even, df, planes[o]), hn::Store(odd, df, planes[o + 1]);
        }
        hn::Store(at(4 + 3 * interpolated), df, planes[4 + 3 * interpolated]);
        const auto plane_of = [&](int o) { return hn::Load(df, planes[o]); };
        const VF dI = hn::Sub(fi, plane_of(0)), dJ = hn::Sub(fj, plane_of(1));
        const auto plane = [&](int o) {
          return hn::Add(hn::Add(plane_of(o), hn::Mul(plane_of(o + 1), dI)), hn::Mul(plane_of(o + 2), dJ));
        };
        q = plane(2);
        for (int a = 0; a < interpolated; ++a) value[a] = plane(5 + 3 * a);
      } else {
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
      }
      const VF inv = hn::Div(one, q);
      const auto covered_f = hn::RebindMask(df, covered);
      for (int a = 0; a < interpolated; ++a) hn::CompressStore(hn::Mul(value[a], inv), covered_f, df, out[a] + n);
      n += hn::CompressStore(hn::Add(hn::Set(di, p), hn::Iota(di, 0)), covered, di, pixels + n);
    }
  }
  return n;
}

// `bytes` bytes of line to out: the whole vectors of out's aligned span
// streamed (no read of the cache lines they fill), the ends stored.
HWY_INLINE void StreamRow(const std::uint8_t* line, int bytes, std::uint8_t* out) {
  const hn::ScalableTag<std::uint8_t> d;
  const auto lanes = static_cast<int>(hn::Lanes(d));
  const int head = std::min(bytes, static_cast<int>((lanes - reinterpret_cast<std::uintptr_t>(out) % lanes) % lanes));
  std::memcpy(out, line, static_cast<std::size_t>(head));
  int b = head;
  for (; b + lanes <= bytes; b += lanes) hn::Stream(hn::LoadU(d, line + b), d, out + b);
  std::memcpy(out + b, line + b, static_cast<std::size_t>(bytes - b));
}

void FillWords(std::uint32_t* to, std::size_t n, std::uint32_t value) {
  const hn::ScalableTag<std::uint32_t> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto v = hn::Set(d, value);
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) hn::StoreU(v, d, to + i);
  for (; i < n; ++i) to[i] = value;
}

void StreamRows(const std::uint8_t* from, std::ptrdiff_t from_step, int bytes, int h, std::uint8_t* to,
                std::ptrdiff_t to_step) {
  for (int j = 0; j < h; ++j) StreamRow(from + j * from_step, bytes, to + j * to_step);
  hwy::FlushStream();  // the streamed lines visible to the threads that read the image next
}

// write_tile_colors_scalar, four pixels (one row of a 4 x 4 block) at a
// time: their bytes packed to 12 in a 16-byte store, the next store
// overwriting the 4 past them; near a row's end, through a buffer. With
// `stream`, whole rows of a tile are assembled (on AVX-512 four at a time,
// 16 pixels a store), then streamed.
void WriteTileColors(const std::uint32_t* colors, const std::uint32_t* depth, std::uint32_t cleared,
                     std::uint32_t background, int w, int h, std::uint8_t* rows, std::ptrdiff_t row_step,
                     bool stream) {
#if HWY_TARGET == HWY_SCALAR
  (void)stream;
  write_tile_colors_scalar(colors, depth, cleared, background, w, h, rows, row_step);
#else
  const hn::Full128<std::uint32_t> du;
  const hn::Full128<std::uint8_t> d8;
  const auto bg = hn::Set(du, background), empty = hn::Set(du, cleared);
  alignas(16) static constexpr std::uint8_t pack[16] = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 15, 15, 15, 15};
  const auto table = hn::Load(d8, pack);
  // Pixels i..i + 3 of row j, their 12 bytes first in the vector.
  const auto packed = [&](int i, int j) {
    const int p = tile_index(i, j);
    const auto rgb = hn::IfThenElse(hn::Eq(hn::Load(du, depth + p), empty), bg, hn::Load(du, colors + p));
    return hn::TableLookupBytes(hn::BitCast(d8, rgb), table);
  };
  if (stream && w == raster_tile_size) {
#if HWY_TARGET <= HWY_AVX3
    // Four rows at a time (a row of blocks), 16 pixels of each from four
    // blocks: the blocks' colors chosen whole, their 128-bit rows transposed
    // to the pixels' rows, each row's 16 pixels packed to 48 bytes (bytes
    // within each 128-bit row, then words across them) in one store that
    // runs 16 bytes past them; then the rows streamed.
    const hn::Full512<std::uint32_t> dw;
    const hn::Full512<std::uint8_t> db;
    const auto bg_w = hn::Set(dw, background), empty_w = hn::Set(dw, cleared);
    const auto table_w = hn::LoadDup128(db, pack);
    alignas(64) static constexpr std::uint32_t words[16] = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 15, 15, 15, 15};
    const auto gather = hn::SetTableIndices(dw, words);
    HWY_ALIGN std::uint8_t lines[4][3 * raster_tile_size + 16];
    for (int j0 = 0; j0 < h; j0 += 4) {
      for (int i = 0; i < w; i += 16) {
        __m512i block[4];
        for (int b = 0; b < 4; ++b) {
          const int p = tile_index(i + 4 * b, j0);
          block[b] = hn::IfThenElse(hn::Eq(hn::LoadU(dw, depth + p), empty_w), bg_w, hn::LoadU(dw, colors + p)).raw;
        }
        const __m512i low01 = _mm512_shuffle_i32x4(block[0], block[1], 0x44);   // rows 0, 1 of blocks 0, 1
        const __m512i high01 = _mm512_shuffle_i32x4(block[0], block[1], 0xEE);  // rows 2, 3
        const __m512i low23 = _mm512_shuffle_i32x4(block[2], block[3], 0x44);
        const __m512i high23 = _mm512_shuffle_i32x4(block[2], block[3], 0xEE);
        const __m512i row[4] = {_mm512_shuffle_i32x4(low01, low23, 0x88), _mm512_shuffle_i32x4(low01, low23, 0xDD),
                                _mm512_shuffle_i32x4(high01, high23, 0x88), _mm512_shuffle_i32x4(high01, high23, 0xDD)};
        for (int r = 0; r < 4; ++r) {
          const auto bytes = hn::TableLookupBytes(hn::BitCast(db, hn::Vec512<std::uint32_t>{row[r]}), table_w);
          hn::StoreU(hn::BitCast(db, hn::TableLookupLanes(hn::BitCast(dw, bytes), gather)), db, lines[r] + 3 * i);
        }
      }
      for (int r = 0; r < 4 && j0 + r < h; ++r) StreamRow(lines[r], 3 * w, rows + (j0 + r) * row_step);
    }
#else
    // Each row assembled (its last store 4 bytes past it), then streamed; a
    // loop of its own: the row's end through a buffer as below costs a
    // quarter more.
    HWY_ALIGN std::uint8_t line[3 * raster_tile_size + 4];
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; i += 4) hn::StoreU(packed(i, j), d8, line + 3 * i);
      StreamRow(line, 3 * w, rows + j * row_step);
    }
#endif
    hwy::FlushStream();
    return;
  }
  for (int j = 0; j < h; ++j) {
    std::uint8_t* out = rows + j * row_step;
    for (int i = 0; i < w; i += 4) {
      const auto bytes = packed(i, j);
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

SampleClasses ClassifySamples(const SampleBuffersIn& in, std::uint32_t cleared, int w, int h,
                              const std::uint32_t* layout, std::uint16_t* sources, std::uint32_t* edges,
                              std::uint32_t* layouts) {
  const hn::ScalableTag<std::int32_t> di;
  const hn::Rebind<std::uint16_t, decltype(di)> d16;
  using VI = hn::Vec<decltype(di)>;
  const auto lanes = static_cast<int>(hn::Lanes(di));
  // Depths are below 2^24 and compare alike as signed integers.
  const VI clear = hn::Set(di, static_cast<std::int32_t>(cleared));
  const VI zero = hn::Zero(di), one = hn::Set(di, 1), two = hn::Set(di, 2), three = hn::Set(di, 3),
           background = hn::Set(di, 4), all_background = hn::Set(di, 04444);
  const VI width = hn::Set(di, w), height = hn::Set(di, h);
  const auto* lookup = reinterpret_cast<const std::int32_t*>(layout);
  VI most = zero;  // layout & 3 at the edges
  int count = 0;
  for (int p = 0; p < raster_tile_size * raster_tile_size; p += lanes) {
    VI d0, d1, d2, d3, i0, i1, i2, i3;
    hn::LoadInterleaved4(di, reinterpret_cast<const std::int32_t*>(in.depth) + sample_index(p, 0), d0, d1, d2, d3);
    hn::LoadInterleaved4(di, reinterpret_cast<const std::int32_t*>(in.ids) + sample_index(p, 0), i0, i1, i2, i3);
    hn::StoreU(d0, di, reinterpret_cast<std::int32_t*>(in.depth0) + p);
    hn::StoreU(i0, di, reinterpret_cast<std::int32_t*>(in.ids0) + p);
    const auto c0 = hn::Lt(d0, clear), c1 = hn::Lt(d1, clear), c2 = hn::Lt(d2, clear), c3 = hn::Lt(d3, clear);
    const auto m01 = hn::And(c0, hn::Eq(i0, i1)), m02 = hn::And(c0, hn::Eq(i0, i2)), m03 = hn::And(c0, hn::Eq(i0, i3));
    const auto m12 = hn::And(c1, hn::Eq(i1, i2)), m13 = hn::And(c1, hn::Eq(i1, i3)), m23 = hn::And(c2, hn::Eq(i2, i3));
    const VI s0 = hn::IfThenZeroElse(c0, background);
    const VI s1 = hn::IfThenElse(c1, hn::IfThenZeroElse(m01, one), background);
    const VI s2 = hn::IfThenElse(c2, hn::IfThenZeroElse(m02, hn::IfThenElse(m12, one, two)), background);
    const VI s3 = hn::IfThenElse(c3, hn::IfThenZeroElse(m03, hn::IfThenElse(m13, one, hn::IfThenElse(m23, two, three))),
                                 background);
    const VI from = hn::Or(hn::Or(s0, hn::ShiftLeft<3>(s1)), hn::Or(hn::ShiftLeft<6>(s2), hn::ShiftLeft<9>(s3)));
    hn::StoreU(hn::DemoteTo(d16, from), d16, sources + p);
    // The pixel's place: tile_index's inverse (16 blocks a row).
    static_assert(raster_tile_size == 64);
    const VI pixel = hn::Iota(di, p);
    const VI i = hn::Or(hn::ShiftLeft<2>(hn::And(hn::ShiftRight<4>(pixel), hn::Set(di, 15))), hn::And(pixel, three));
    const VI j = hn::Or(hn::ShiftLeft<2>(hn::ShiftRight<8>(pixel)), hn::And(hn::ShiftRight<2>(pixel), three));
    const auto edge = hn::AndNot(hn::Or(hn::Eq(from, zero), hn::Eq(from, all_background)),
                                 hn::And(hn::Lt(i, width), hn::Lt(j, height)));
    if (hn::AllFalse(di, edge)) continue;
    const VI code = hn::GatherIndex(di, lookup, from);  // every source code is an index of layout
    most = hn::Max(most, hn::IfThenElseZero(edge, hn::And(code, three)));
    hn::CompressStore(code, edge, di, reinterpret_cast<std::int32_t*>(layouts) + count);
    count += static_cast<int>(hn::CompressStore(pixel, edge, di, reinterpret_cast<std::int32_t*>(edges) + count));
  }
  return {count, 1 + hn::GetLane(hn::MaxOfLanes(di, most))};
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(InterpolateTile);
HWY_EXPORT(WriteTileColors);
HWY_EXPORT(FillWords);
HWY_EXPORT(StreamRows);
HWY_EXPORT(ClassifySamples);

std::size_t interpolate_tile(const InterpolateInput& in, float* const out[], std::int32_t* pixels) {
  return HWY_DYNAMIC_DISPATCH(InterpolateTile)(in, out, pixels);
}

void write_tile_colors(const std::uint32_t* colors, const std::uint32_t* depth, std::uint32_t cleared,
                       std::uint32_t background, int w, int h, std::uint8_t* rows, std::ptrdiff_t row_step,
                       bool stream) {
  HWY_DYNAMIC_DISPATCH(WriteTileColors)(colors, depth, cleared, background, w, h, rows, row_step, stream);
}

void stream_rows(const std::uint8_t* from, std::ptrdiff_t from_step, int bytes, int h, std::uint8_t* to,
                 std::ptrdiff_t to_step) {
  HWY_DYNAMIC_DISPATCH(StreamRows)(from, from_step, bytes, h, to, to_step);
}

void fill_words(std::uint32_t* to, std::size_t n, std::uint32_t value) {
  HWY_DYNAMIC_DISPATCH(FillWords)(to, n, value);
}

SampleClasses classify_samples(const SampleBuffersIn& in, std::uint32_t cleared, int w, int h,
                               const std::uint32_t* layout, std::uint16_t* sources, std::uint32_t* edges,
                               std::uint32_t* layouts) {
  return HWY_DYNAMIC_DISPATCH(ClassifySamples)(in, cleared, w, h, layout, sources, edges, layouts);
}

// The scalar definitions.
SampleClasses classify_samples_scalar(const SampleBuffersIn& in, std::uint32_t cleared, int w, int h,
                                      const std::uint32_t* layout, std::uint16_t* sources, std::uint32_t* edges,
                                      std::uint32_t* layouts) noexcept {
  constexpr unsigned background = 4;
  SampleClasses classes;
  for (int p = 0; p < raster_tile_size * raster_tile_size; ++p) {
    const auto depth = [&](int k) { return in.depth[sample_index(p, k)]; };
    const auto ids = [&](int k) { return in.ids[sample_index(p, k)]; };
    in.depth0[p] = depth(0), in.ids0[p] = ids(0);
    bool drawn[4];
    for (int k = 0; k < 4; ++k) drawn[k] = depth(k) < cleared;
    unsigned from = 0;
    for (int k = 0; k < 4; ++k) {
      unsigned source = background;
      if (drawn[k]) {
        source = static_cast<unsigned>(k);
        for (int j = k - 1; j >= 0; --j)
          if (drawn[j] && ids(j) == ids(k)) source = static_cast<unsigned>(j);
      }
      from |= source << (3 * k);
    }
    sources[p] = static_cast<std::uint16_t>(from);
    if (from == 0 || from == 04444 || tile_pixel(p).i >= w || tile_pixel(p).j >= h) continue;
    edges[classes.edges] = static_cast<std::uint32_t>(p);
    layouts[classes.edges++] = layout[from];
    classes.layers = std::max(classes.layers, 1 + static_cast<int>(layout[from] & 3u));
  }
  return classes;
}

void write_tile_colors_scalar(const std::uint32_t* colors, const std::uint32_t* depth, std::uint32_t cleared,
                              std::uint32_t background, int w, int h, std::uint8_t* rows,
                              std::ptrdiff_t row_step) noexcept {
  for (int j = 0; j < h; ++j) {
    std::uint8_t* out = rows + j * row_step;
    for (int i = 0; i < w; ++i, out += 3) {
      const int p = tile_index(i, j);
      const std::uint32_t rgb = depth[p] != cleared ? colors[p] : background;
      out[0] = static_cast<std::uint8_t>(rgb), out[1] = static_cast<std::uint8_t>(rgb >> 8),
      out[2] = static_cast<std::uint8_t>(rgb >> 16);
    }
  }
}

}  // namespace glint
#endif  // HWY_ONCE
