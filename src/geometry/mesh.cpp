#include "glint/mesh.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

namespace {
struct Vec2i {
  int x, y;
};
}  // namespace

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

void compute_normals(Mesh& mesh, const NormalOptions& options, const std::vector<std::uint32_t>* groups) {
  const std::size_t triangles = mesh.triangle_count();
  const std::size_t vertices = mesh.positions.size();
  // Face normals: the cross product, twice the area long; and the unit ones.
  std::vector<Vec3> face(triangles), unit(triangles);
  for (std::size_t t = 0; t < triangles; ++t) {
    const Vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
               c = mesh.positions[mesh.indices[3 * t + 2]];
    face[t] = glm::cross(b - a, c - a);
    if (!std::isfinite(face[t].x + face[t].y + face[t].z)) face[t] = Vec3(0.0f);
    const float len = glm::length(face[t]);
    unit[t] = len > 0.0f ? face[t] / len : Vec3(0.0f);
  }
  // The corners around each vertex.
  std::vector<std::uint32_t> start(vertices + 1, 0), corners(3 * triangles);
  for (std::size_t c = 0; c < 3 * triangles; ++c) ++start[mesh.indices[c] + 1];
  for (std::size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < 3 * triangles; ++c) corners[fill[mesh.indices[c]]++] = static_cast<std::uint32_t>(c);
  }
  const float crease = std::cos(glm::radians(std::clamp(options.crease_angle, 0.0f, 180.0f)));
  auto weight = [&](std::size_t corner) {
    const std::size_t t = corner / 3;
    if (options.weighting == NormalOptions::Weighting::area) return face[t];
    // The face's angle at this corner.
    const std::size_t k = corner % 3;
    const Vec3 p = mesh.positions[mesh.indices[corner]];
    const Vec3 e1 = mesh.positions[mesh.indices[3 * t + (k + 1) % 3]] - p;
    const Vec3 e2 = mesh.positions[mesh.indices[3 * t + (k + 2) % 3]] - p;
    const float l = glm::length(e1) * glm::length(e2);
    const float angle = l > 0.0f ? std::acos(std::clamp(glm::dot(e1, e2) / l, -1.0f, 1.0f)) : 0.0f;
    return angle * unit[t];
  };
  Mesh out;
  out.material = mesh.material;
  out.indices.resize(3 * triangles);
  std::vector<std::vector<std::pair<Vec3, std::uint32_t>>> made(vertices);  // per vertex: the normals made so far
  for (std::size_t c = 0; c < 3 * triangles; ++c) {
    const std::uint32_t v = mesh.indices[c];
    const std::size_t t = c / 3;
    const std::uint32_t group = groups ? (*groups)[t] : 1u;
    Vec3 sum(0.0f);
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const std::size_t other = corners[i], u = other / 3;
      const bool shared = u == t || (!options.faceted && group != 0 && (!groups || (*groups)[u] == group) &&
                                     glm::dot(unit[t], unit[u]) >= crease);
      if (shared) sum += weight(other);
    }
    const float len = glm::length(sum);
    const Vec3 normal = len > 0.0f ? sum / len : (glm::length(unit[t]) > 0.0f ? unit[t] : Vec3(0.0f, 0.0f, 1.0f));
    std::uint32_t index = 0;
    bool found = false;
    for (const auto& [n, i] : made[v])
      if (n == normal) index = i, found = true;
    if (!found) {
      index = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
      out.normals.push_back(normal);
      if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[v]);
      if (!mesh.texcoords.empty()) out.texcoords.push_back(mesh.texcoords[v]);
      made[v].emplace_back(normal, index);
    }
    out.indices[c] = index;
  }
  mesh = std::move(out);
}

namespace {
// Indices of a grid of (columns + 1) x (rows + 1) vertices laid out row by
// row from `base`, two counter-clockwise triangles per cell.
void add_grid(Mesh& mesh, int columns, int rows, std::size_t base = 0) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const auto a = static_cast<std::uint32_t>(base + static_cast<std::size_t>(r * (columns + 1) + c));
      const auto b = a + static_cast<std::uint32_t>(columns + 1);
      mesh.indices.insert(mesh.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
    }
}
// A disc of `slices` triangles around (0, 0, z), facing +z or -z.
void add_disc(Mesh& mesh, float radius, float z, int slices, bool up) {
  constexpr float two_pi = 2.0f * std::numbers::pi_v<float>;
  const Vec3 n(0.0f, 0.0f, up ? 1.0f : -1.0f);
  const auto center = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(0.0f, 0.0f, z);
  mesh.normals.push_back(n);
  mesh.texcoords.emplace_back(0.5f, 0.5f);
  for (int i = 0; i <= slices; ++i) {
    const float u = two_pi * static_cast<float>(i) / static_cast<float>(slices);
    mesh.positions.emplace_back(radius * std::cos(u), radius * std::sin(u), z);
    mesh.normals.push_back(n);
    mesh.texcoords.emplace_back(0.5f + 0.5f * std::cos(u), 0.5f + 0.5f * std::sin(u));
  }
  for (int i = 0; i < slices; ++i) {
    const auto a = center + 1 + static_cast<std::uint32_t>(i), b = a + 1;
    if (up)
      mesh.indices.insert(mesh.indices.end(), {center, a, b});
    else
      mesh.indices.insert(mesh.indices.end(), {center, b, a});
  }
}

// The side of a cone frustum about z from radius r0 at z0 to r1 at z1, with
// the analytic normals of the surface of revolution.
void add_side(Mesh& mesh, float r0, float z0, float r1, float z1, int slices) {
  constexpr float two_pi = 2.0f * std::numbers::pi_v<float>;
  // The profile's 2D normal (z', -r') rotated about the axis, outward.
  const float dr = r1 - r0, dz = z1 - z0, len = std::sqrt(dr * dr + dz * dz);
  const float nr = dz / len, nz = -dr / len;
  const std::size_t base = mesh.positions.size();
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= slices; ++i) {
      const float u = two_pi * static_cast<float>(i) / static_cast<float>(slices);
      const float r = j ? r1 : r0;
      mesh.positions.emplace_back(r * std::cos(u), r * std::sin(u), j ? z1 : z0);
      mesh.normals.emplace_back(nr * std::cos(u), nr * std::sin(u), nz);
      mesh.texcoords.emplace_back(static_cast<float>(i) / static_cast<float>(slices), static_cast<float>(j));
    }
  add_grid(mesh, slices, 1, base);
}

}  // namespace

Mesh make_cube(float size) {
  Mesh mesh;
  const float h = size / 2;
  // Each face: its normal and two axes spanning it, counter-clockwise seen from outside.
  const Vec3 faces[6][3] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                            {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                            {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
  for (const auto& f : faces) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const Vec2i corner : {Vec2i{-1, -1}, Vec2i{1, -1}, Vec2i{1, 1}, Vec2i{-1, 1}}) {
      mesh.positions.push_back(h * (f[0] + float(corner.x) * f[1] + float(corner.y) * f[2]));
      mesh.normals.push_back(f[0]);
      mesh.texcoords.emplace_back(0.5f * float(corner.x + 1), 0.5f * float(corner.y + 1));
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return mesh;
}

Mesh make_plane(float size, int subdivisions) {
  Mesh mesh;
  for (int j = 0; j <= subdivisions; ++j)
    for (int i = 0; i <= subdivisions; ++i) {
      const float x = size * (static_cast<float>(i) / static_cast<float>(subdivisions) - 0.5f);
      const float y = size * (static_cast<float>(j) / static_cast<float>(subdivisions) - 0.5f);
      mesh.positions.emplace_back(x, y, 0.0f);
      mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
      mesh.texcoords.emplace_back(static_cast<float>(i) / static_cast<float>(subdivisions),
                                  static_cast<float>(j) / static_cast<float>(subdivisions));
    }
  add_grid(mesh, subdivisions, subdivisions);
  return mesh;
}

Mesh make_cylinder(float radius, float height, int slices, bool caps) {
  Mesh mesh;
  add_side(mesh, radius, -height / 2, radius, height / 2, slices);
  if (caps) {
    add_disc(mesh, radius, -height / 2, slices, false);
    add_disc(mesh, radius, height / 2, slices, true);
  }
  return mesh;
}

Mesh make_cone(float radius, float height, int slices, bool caps) {
  Mesh mesh;
  // The apex is a ring of coincident vertices, each with its slice's normal.
  add_side(mesh, radius, -height / 2, 0.0f, height / 2, slices);
  if (caps) add_disc(mesh, radius, -height / 2, slices, false);
  return mesh;
}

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
      mesh.texcoords.emplace_back(static_cast<float>(i) / static_cast<float>(slices),
                                  static_cast<float>(j) / static_cast<float>(rings));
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
      mesh.texcoords.emplace_back(static_cast<float>(i) / static_cast<float>(slices),
                                  static_cast<float>(j) / static_cast<float>(stacks));
    }
  }
  add_grid(mesh, slices, stacks);
  return mesh;
}

void save_obj(const Mesh& mesh, const std::filesystem::path& path) {
  std::ofstream out(path);
  out.precision(9);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& p = mesh.positions[v];
    out << "v " << p.x << ' ' << p.y << ' ' << p.z;
    if (!mesh.colors.empty()) out << ' ' << mesh.colors[v].r << ' ' << mesh.colors[v].g << ' ' << mesh.colors[v].b;
    out << '\n';
  }
  for (const Vec2& t : mesh.texcoords) out << "vt " << t.x << ' ' << t.y << '\n';
  for (const Vec3& n : mesh.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
  const char* between = mesh.texcoords.empty() ? "//" : "/";
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    out << 'f';
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.indices[t + k] + 1;
      out << ' ' << v << between;
      if (!mesh.texcoords.empty()) out << v << '/';
      out << v;
    }
    out << '\n';
  }
  if (!out) throw InputError(path.string(), "cannot write file");
}

void set_runs(Mesh& mesh, std::vector<MeshRun> runs) {
  if (runs.size() < 2) return;
  const std::size_t triangles = mesh.triangle_count();
  std::vector<Vec3> positions, normals, colors;
  std::vector<Vec2> texcoords;
  positions.reserve(mesh.positions.size()), normals.reserve(mesh.normals.size()), colors.reserve(mesh.colors.size());
  texcoords.reserve(mesh.texcoords.size());
  std::vector<std::uint32_t> run_of(mesh.positions.size(), UINT32_MAX), local(mesh.positions.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    runs[r].first_vertex = positions.size();
    const std::size_t end = r + 1 < runs.size() ? runs[r + 1].first_triangle : triangles;
    for (std::size_t c = 3 * runs[r].first_triangle; c < 3 * end; ++c) {
      const std::uint32_t v = mesh.indices[c];
      if (run_of[v] != r) {
        run_of[v] = static_cast<std::uint32_t>(r);
        local[v] = static_cast<std::uint32_t>(positions.size());
        positions.push_back(mesh.positions[v]);
        normals.push_back(mesh.normals[v]);
        if (!mesh.colors.empty()) colors.push_back(mesh.colors[v]);
        if (!mesh.texcoords.empty()) texcoords.push_back(mesh.texcoords[v]);
      }
      mesh.indices[c] = local[v];
    }
  }
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.colors = std::move(colors);
  mesh.texcoords = std::move(texcoords);
  mesh.runs = std::move(runs);
}

}  // namespace glint
