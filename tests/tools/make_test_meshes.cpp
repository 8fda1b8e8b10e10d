// Writes the generated meshes of the conformance suite (OBJ with vn normals):
//   make_test_meshes DIR
#include "glint/mesh.hpp"

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_test_meshes DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  glint::save_obj(glint::make_torus(1.0f, 0.4f, 48, 24), dir / "torus.obj");
  glint::save_obj(glint::make_sphere(1.0f, 48, 24), dir / "sphere.obj");
  glint::save_obj(glint::make_sphere(1.0f, 12, 6), dir / "coarse_sphere.obj");
  // A ground plane of 16 x 16 quads in z = 0, normals +z.
  glint::Mesh plane;
  const int n = 16;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      plane.positions.push_back({-1.0f + 2.0f * float(i) / n, -1.0f + 2.0f * float(j) / n, 0.0f});
      plane.normals.push_back({0.0f, 0.0f, 1.0f});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (n + 1) + i), b = a + n + 1;
      plane.indices.insert(plane.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
    }
  glint::save_obj(plane, dir / "plane.obj");
}
