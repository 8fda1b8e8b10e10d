// Triangle meshes: loading Wavefront OBJ/MTL, generating primitives, normals.
#pragma once

#include "glint/error.hpp"
#include "glint/shading.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint {

// A run of triangles one OBJ `usemtl` gives a material: OpenGL draws each
// run as a draw call of its own, in file order.
struct MeshRun {
  std::size_t first_triangle = 0;    // up to the next run's first triangle
  std::size_t first_vertex = 0;      // its triangles use only vertices from here to the next run's first
  std::string name;                  // the usemtl name ("" for the default material)
  std::optional<Material> material;  // from the MTL libraries, when one defines it
};

struct Profile;

// An indexed triangle mesh in object space; normals are per vertex, unit length.
struct Mesh {
  std::vector<Vec3> positions;         // object-space vertex positions
  std::vector<Vec3> normals;           // one per position
  // Vertex colors, rgb (OBJ `v x y z r g b`): one per position, or empty.
  std::vector<Vec3> colors;
  // Texture coordinates (s, t) (OBJ `vt`): one per position, or empty.
  std::vector<Vec2> texcoords;
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise front faces
  std::optional<Material> material;    // the OBJ's first MTL material used by a face, when it has one
  // Two or more runs of faces with their own materials, in file order, from
  // triangle 0 and vertex 0 on; empty: one material for the whole mesh.
  std::vector<MeshRun> runs;
  // A surface of revolution's profile (make_revolve), for the probe; else null.
  std::shared_ptr<const Profile> profile;

  std::size_t triangle_count() const noexcept { return indices.size() / 3; }
};

// How normals are made for a mesh that has none.
struct NormalOptions {
  enum class Weighting {
    area,   // each face counts by its area
    angle,  // each face counts by its angle at the vertex
  } weighting = Weighting::area;
  float crease_angle = 180.0f;  // degrees: faces meeting at a sharper angle do not share normals
  bool faceted = false;         // every face its own normal (flat look under any shading)
};

// Sets the mesh's runs (each with its first_triangle, name and material, in
// order) and gives each run vertices of its own, as a draw call per run has:
// first_vertex is set, and a vertex shared by two runs is copied. Fewer than
// two runs leave the mesh as it is (one material for all of it).
void set_runs(Mesh& mesh, std::vector<MeshRun> runs);

// Loads an OBJ file. `vn` normals are used where every face corner has one;
// otherwise smooth normals are computed. The first MTL material used by a face
// becomes `material` (Ke, Ka, Kd, Ks, Ns); where `usemtl` changes the
// material, `runs` holds each run's, its vertices apart. Errors name the file and line; a
// mesh that would take more than max_bytes is refused while it is read.
// Without `vn` normals, they are made with `normals` (default: area-weighted,
// smooth) and the file's smoothing groups, when it has `s` statements.
Mesh load_obj(const std::filesystem::path& path, Warnings* warnings = nullptr, std::size_t max_bytes = SIZE_MAX,
              const NormalOptions& normals = {});

// Replaces the normals by area-weighted averages of the face normals at each vertex.
void compute_smooth_normals(Mesh& mesh);

// Normals from the faces, splitting vertices where faces do not share a
// normal (crease angle, faceted, or different smoothing groups). `groups`, if
// given, holds each triangle's OBJ smoothing group: faces share normals only
// within a nonzero group; group 0 ("s off") is faceted.
void compute_normals(Mesh& mesh, const NormalOptions& options, const std::vector<std::uint32_t>* groups = nullptr);

// A cube centred at the origin, edges `size` long, one flat normal per face.
Mesh make_cube(float size);

// A square in z = 0, `size` wide, facing +z, cut into subdivisions^2 quads.
Mesh make_plane(float size, int subdivisions);

// A cylinder about the z axis from -height/2 to height/2; caps close its ends.
Mesh make_cylinder(float radius, float height, int slices, bool caps);

// A cone about the z axis, base at -height/2, apex at height/2; caps close its base.
Mesh make_cone(float radius, float height, int slices, bool caps);

// A torus around the z axis: `major` radius of the ring, `minor` of the tube.
Mesh make_torus(float major, float minor, int slices, int rings);

// The Utah teapot (Newell's 32 bicubic Bezier patches, in Blinn's
// proportions: 3.15 tall, 6.434 from handle to spout, the body 4 across),
// upright along +z with its bounds' centre at the origin; each patch cut into subdivisions^2 quads, normals
// from the patch derivatives.
Mesh make_teapot(int subdivisions);

// A UV sphere centred at the origin, poles on the z axis.
Mesh make_sphere(float radius, int slices, int stacks);

// Writes `mesh` as OBJ text with `v` (and its colors) and `vn` lines (for tests and tools).
void save_obj(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace glint

namespace glint {

// A profile curve in the (r, z) half-plane, r >= 0, for surfaces of revolution.
struct Profile {
  enum class Curve {
    polyline,  // the points themselves
    bezier,    // cubic Bezier pieces: 3k + 1 control points
    bspline,   // uniform cubic B-spline: at least 4 control points
  } curve = Curve::polyline;
  std::vector<glm::vec2> points;  // (r, z)
  int samples = 16;               // points per Bezier piece or B-spline span
  float crease_angle = 30.0f;     // degrees: sharper profile corners get split normals
};

// The surface of revolution of `profile` about the z axis: `segments` steps
// over `angle` degrees (360: closed). Normals come from the profile's tangent:
// N is along (z' cos theta, z' sin theta, -r'), oriented outward, and along the
// axis where r = 0. Throws std::invalid_argument for a profile that is too short.
Mesh make_revolve(const Profile& profile, int segments, float angle = 360.0f);

// The point of the profile curve nearest to (r, z): its parameter t (the
// piece or segment index plus the position along it, in [0, 1]), the curve's
// point (r(t), z(t)) and derivative (r'(t), z'(t)) there, and the sign that
// make_revolve gives (z', -r') to point outward (+1 or -1).
struct ProfilePoint {
  float t = 0;
  glm::vec2 point{0.0f}, derivative{0.0f};
  float orientation = 1;
};
ProfilePoint profile_point(const Profile& profile, glm::vec2 rz);

}  // namespace glint
