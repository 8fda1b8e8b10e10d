// The Utah teapot, tessellated from its bicubic Bezier patches.
#include "glint/mesh.hpp"

#include <glm/geometric.hpp>

#include <array>
#include <cmath>
#include <cstdint>

namespace glint {
namespace {

#include "teapot_data.inc"

constexpr int teapot_vertex_count = static_cast<int>(std::size(teapot_vertices) / 3);

Vec3 control_point(int i) {
  return Vec3(static_cast<float>(teapot_vertices[3 * i]), static_cast<float>(teapot_vertices[3 * i + 1]),
              static_cast<float>(teapot_vertices[3 * i + 2]));
}
constexpr bool indices_in_range() {
  for (std::uint16_t i : teapot_patches)
    if (i >= teapot_vertex_count) return false;
  return true;
}
static_assert(indices_in_range(), "the teapot's patches refer to control points it lacks");

// The cubic Bernstein polynomials at t, and their derivatives.
std::array<float, 4> bernstein(float t) {
  const float s = 1.0f - t;
  return {s * s * s, 3.0f * t * s * s, 3.0f * t * t * s, t * t * t};
}
std::array<float, 4> bernstein_derivative(float t) {
  const float s = 1.0f - t;
  return {-3.0f * s * s, 3.0f * s * s - 6.0f * t * s, 6.0f * t * s - 3.0f * t * t, 3.0f * t * t};
}

struct Patch {
  std::array<Vec3, 16> p;  // p[4 * row + column]

  // The point at (u, v): u along a row, v down the columns; and dP/du, dP/dv.
  void evaluate(float u, float v, Vec3& point, Vec3& du, Vec3& dv) const {
    const auto bu = bernstein(u), bv = bernstein(v), dbu = bernstein_derivative(u), dbv = bernstein_derivative(v);
    point = du = dv = Vec3(0.0f);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        const Vec3& q = p[4 * r + c];
        point += bv[r] * bu[c] * q;
        du += bv[r] * dbu[c] * q;
        dv += dbv[r] * bu[c] * q;
      }
  }

  // The unit normal at (u, v), from the derivatives: dP/du x dP/dv, which
  // points outward for Newell's patches. Where the patch collapses to a point
  // (the lid's knob, the bottom's centre) the cross product vanishes; the
  // normal there is the limit from inside the patch.
  Vec3 normal(float u, float v) const {
    Vec3 point, du, dv;
    evaluate(u, v, point, du, dv);
    // The patches are about one unit across, so their derivatives are of
    // that order except where an edge collapses, and there they vanish but
    // for rounding.
    const Vec3 n = glm::cross(du, dv);
    if (glm::length(du) > 1e-4f && glm::length(dv) > 1e-4f && glm::length(n) > 1e-8f) return glm::normalize(n);
    // The limit from just inside the patch.
    const float h = 1e-3f;
    Vec3 inner_point, inner_du, inner_dv;
    evaluate(u + (u < 0.5f ? h : -h), v + (v < 0.5f ? h : -h), inner_point, inner_du, inner_dv);
    const Vec3 inner = glm::normalize(glm::cross(inner_du, inner_dv));
    // On the axis the surface is flat across it: straight up or down.
    if (std::abs(point.x) < 1e-5f && std::abs(point.y) < 1e-5f)
      return Vec3(0.0f, 0.0f, inner.z < 0.0f ? -1.0f : 1.0f);
    return inner;
  }
};

}  // namespace

Mesh make_teapot(int subdivisions) {
  const int n = subdivisions < 1 ? 1 : subdivisions;
  Mesh mesh;
  // Bounds of the control points, to centre the teapot on the origin.
  Vec3 lo(1e30f), hi(-1e30f);
  for (int i = 0; i < teapot_vertex_count; ++i) {
    const Vec3 q = control_point(i);
    lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
  const Vec3 centre(0.0f, 0.0f, 0.5f * (lo.z + hi.z));
  for (int k = 0; k < 32; ++k) {
    Patch patch;
    for (int i = 0; i < 16; ++i) {
      const int v = teapot_patches[16 * k + i];
      patch.p[static_cast<std::size_t>(i)] = control_point(v) - centre;
    }
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float u = static_cast<float>(i) / static_cast<float>(n), v = static_cast<float>(j) / static_cast<float>(n);
        Vec3 point, du, dv;
        patch.evaluate(u, v, point, du, dv);
        mesh.positions.push_back(point);
        mesh.normals.push_back(patch.normal(u, v));
      }
    const auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
    // Counter-clockwise seen from outside (the side the normals point to);
    // triangles collapsed where the patch meets itself are left out.
    const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      const Vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
      if (pa == pb || pb == pc || pa == pc) return;
      mesh.indices.insert(mesh.indices.end(), {a, b, c});
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        add(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        add(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }
  return mesh;
}

}  // namespace glint
