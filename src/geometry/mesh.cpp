#include "glint/mesh.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

namespace glint {

void compute_smooth_normals(Mesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), Vec3(0.0f));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const auto i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    // The cross product's length is twice the area: an area-weighted sum.
    const Vec3 n = glm::cross(mesh.positions[i1] - mesh.positions[i0], mesh.positions[i2] - mesh.positions[i0]);
    if (!std::isfinite(n.x + n.y + n.z)) continue;
    mesh.normals[i0] += n;
    mesh.normals[i1] += n;
    mesh.normals[i2] += n;
  }
  for (Vec3& n : mesh.normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : Vec3(0.0f, 0.0f, 1.0f);
  }
}

namespace {
// Indices of a (u x v) grid of vertices laid out row by row, closed in u when `wrap_u`.
void add_grid(Mesh& mesh, int columns, int rows) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const auto a = static_cast<std::uint32_t>(r * (columns + 1) + c);
      const auto b = a + static_cast<std::uint32_t>(columns + 1);
      mesh.indices.insert(mesh.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
    }
}
}  // namespace

Mesh make_torus(float major, float minor, int slices, int rings) {
  Mesh mesh;
  constexpr float two_pi = 2.0f * std::numbers::pi_v<float>;
  // u goes around the z axis, v around the tube; seams duplicate vertices.
  for (int j = 0; j <= rings; ++j) {
    const float v = two_pi * static_cast<float>(j) / static_cast<float>(rings);
    for (int i = 0; i <= slices; ++i) {
      const float u = two_pi * static_cast<float>(i) / static_cast<float>(slices);
      const Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
      mesh.positions.push_back(Vec3(major * std::cos(u), major * std::sin(u), 0.0f) + minor * n);
      mesh.normals.push_back(n);
    }
  }
  add_grid(mesh, slices, rings);
  return mesh;
}

Mesh make_sphere(float radius, int slices, int stacks) {
  Mesh mesh;
  constexpr float pi = std::numbers::pi_v<float>;
  for (int j = 0; j <= stacks; ++j) {
    const float theta = pi * static_cast<float>(j) / static_cast<float>(stacks) - pi / 2;
    for (int i = 0; i <= slices; ++i) {
      const float phi = 2.0f * pi * static_cast<float>(i) / static_cast<float>(slices);
      const Vec3 n{std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta)};
      mesh.positions.push_back(radius * n);
      mesh.normals.push_back(n);
    }
  }
  add_grid(mesh, slices, stacks);
  return mesh;
}

void save_obj(const Mesh& mesh, const std::filesystem::path& path) {
  std::ofstream out(path);
  out.precision(9);
  for (const Vec3& p : mesh.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const Vec3& n : mesh.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    out << 'f';
    for (int k = 0; k < 3; ++k) out << ' ' << mesh.indices[t + k] + 1 << "//" << mesh.indices[t + k] + 1;
    out << '\n';
  }
  if (!out) throw InputError(path.string(), "cannot write file");
}

}  // namespace glint
