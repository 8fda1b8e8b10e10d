// The vertex kernel: transform, outcodes, viewport transform, snapping and
// GL_NORMALIZE. Its scalar definition is glm's products in glm's order (the
// test computes it the same way).
// Highway's dynamic dispatch: this file is compiled once per SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels/vertex.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "render/kernels/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace glint {
namespace HWY_NAMESPACE {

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
  const V subpixel = hn::Set(d, static_cast<float>(formats::subpixel_units));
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
      hn::Store(sx, di, words[0]), hn::Store(sy, di, words[1]), hn::Store(sz, di, words[2]),
          hn::Store(sw, di, words[3]);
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
      float* o = out.eye_and_normal + 6 * first;
#if HWY_TARGET != HWY_SCALAR
      if (m == lanes) {
        // Each vertex's 6 floats as three pairs, (x, y), (z, nx), (ny, nz), a
        // 64-bit lane each, stored interleaved: half a vector of vertices at a time.
        const hn::Repartition<std::uint64_t, D> du64;
        const hn::Half<hn::RebindToUnsigned<D>> du32;
        const auto pair = [&](int c, auto take) {
          const auto bits = [&](const V& v) { return take(hn::BitCast(hn::RebindToUnsigned<D>(), v)); };
          return hn::Or(hn::PromoteTo(du64, bits(values[c])),
                        hn::ShiftLeft<32>(hn::PromoteTo(du64, bits(values[c + 1]))));
        };
        const auto lower = [&](auto v) { return hn::LowerHalf(du32, v); };
        const auto upper = [&](auto v) { return hn::UpperHalf(du32, v); };
        auto* words = reinterpret_cast<std::uint64_t*>(o);
        hn::StoreInterleaved3(pair(0, lower), pair(2, lower), pair(4, lower), du64, words);
        hn::StoreInterleaved3(pair(0, upper), pair(2, upper), pair(4, upper), du64, words + 3 * (lanes / 2));
        continue;
      }
#endif
      for (int c = 0; c < 6; ++c) hn::Store(values[c], d, soa[c]);
      for (std::size_t i = 0; i < m; ++i, o += 6)
        for (int c = 0; c < 6; ++c) o[c] = soa[c][i];
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace glint
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace glint {

HWY_EXPORT(TransformVertices);

void transform_vertices(const VertexInput& in, const VertexOutput& out) {
  HWY_DYNAMIC_DISPATCH(TransformVertices)(in, out);
}

}  // namespace glint
#endif  // HWY_ONCE
