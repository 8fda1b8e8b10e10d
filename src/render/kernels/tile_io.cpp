// A tile's buffers in and out: the deferred pass's interpolation of
// position and normal, and a tile's colors to the image (beside its scalar
// definition, write_tile_colors_scalar in kernels.hpp).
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

void StreamRows(const std::uint8_t* from, std::ptrdiff_t from_step, int bytes, int h, std::uint8_t* to,
                std::ptrdiff_t to_step) {
  for (int j = 0; j < h; ++j) StreamRow(from + j * from_step, bytes, to + j * to_step);
  hwy::FlushStream();  // the streamed lines visible to the threads that read the image next
}

// write_tile_colors_scalar, four pixels (one row of a 4 x 4 block) at a
// time: their bytes packed to 12 in a 16-byte store, the next store
// overwriting the 4 past them; near a row's end, through a buffer. With
// `stream`, whole rows of a tile are assembled, then streamed.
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
    // Each row assembled (its last store 4 bytes past it), then streamed; a
    // loop of its own: the row's end through a buffer as below costs a
    // quarter more.
    HWY_ALIGN std::uint8_t line[3 * raster_tile_size + 4];
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; i += 4) hn::StoreU(packed(i, j), d8, line + 3 * i);
      StreamRow(line, 3 * w, rows + j * row_step);
    }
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

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(InterpolateTile);
HWY_EXPORT(WriteTileColors);
HWY_EXPORT(StreamRows);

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

// The scalar definition.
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
