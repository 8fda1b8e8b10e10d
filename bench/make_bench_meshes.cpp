// Subdivides the bunny into the benchmark meshes:
//   make_bench_meshes BUNNY.obj OUT_DIR
// writes bunny-235k.obj (3 midpoint subdivisions) and bunny-940k.obj (4),
// with normals interpolated and renormalized at the new vertices.
#include "glint/mesh.hpp"

#include <glm/geometric.hpp>

#include <iostream>
#include <unordered_map>

namespace {

glint::Mesh subdivide(const glint::Mesh& in) {
  glint::Mesh out;
  out.positions = in.positions;
  out.normals = in.normals;
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
    auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::uint32_t>(out.positions.size()));
    if (inserted) {
      out.positions.push_back(0.5f * (out.positions[a] + out.positions[b]));
      out.normals.push_back(glm::normalize(out.normals[a] + out.normals[b]));
    }
    return it->second;
  };
  for (std::size_t t = 0; t < in.triangle_count(); ++t) {
    const std::uint32_t a = in.indices[3 * t], b = in.indices[3 * t + 1], c = in.indices[3 * t + 2];
    const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.indices.insert(out.indices.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_bench_meshes BUNNY.obj OUT_DIR\n";
    return 2;
  }
  glint::Mesh m = glint::load_obj(argv[1]);
  for (int level = 1; level <= 4; ++level) {
    m = subdivide(m);
    if (level == 3) glint::save_obj(m, std::filesystem::path(argv[2]) / "bunny-235k.obj");
    if (level == 4) glint::save_obj(m, std::filesystem::path(argv[2]) / "bunny-940k.obj");
    std::cout << "level " << level << ": " << m.triangle_count() << " triangles\n";
  }
}
