// Generated shapes in scene files: "sphere", "torus", "revolve" and the rest,
// each parameter checked and optional, with a default.
#include "scene/scene_io.hpp"

namespace glint::scene_io {

Mesh read_shape(const Reader& r, const std::string& kind, const Json& j, const std::string& path,
                std::size_t max_mesh_bytes) {
  auto keys = [&](std::initializer_list<std::string_view> k) { r.expect_object(j, path, k); };
  auto positive = [&](const char* key, float fallback) {
    if (!j.contains(key)) return fallback;
    const float v = r.number(j[key], path + "." + key);
    if (!(v > 0.0f)) r.fail(path + "." + key, "must be > 0, found " + Reader::format(v));
    return v;
  };
  auto count = [&](const char* key, int fallback, int min) {
    return j.contains(key) ? r.integer(j[key], path + "." + key, min, 1 << 16) : fallback;
  };
  auto flag = [&](const char* key, bool fallback) {
    return j.contains(key) ? r.boolean(j[key], path + "." + key) : fallback;
  };
  // Refused before it is made when it would exceed the memory limit.
  auto check = [&](double vertices, double triangles) {
    if (vertices * 24.0 + triangles * 12.0 > double(max_mesh_bytes))
      r.fail(path, "the shape needs more than the memory limit of " + std::to_string(max_mesh_bytes >> 20) +
                       " MiB (--max-memory)");
  };
  if (kind == "sphere") {
    keys({"radius", "slices", "stacks"});
    const float radius = positive("radius", 1.0f);
    const int slices = count("slices", 32, 3), stacks = count("stacks", 16, 2);
    check(double(slices + 1) * (stacks + 1), 2.0 * slices * stacks);
    return make_sphere(radius, slices, stacks);
  }
  if (kind == "cube") {
    keys({"size"});
    return make_cube(positive("size", 1.0f));
  }
  if (kind == "plane") {
    keys({"size", "subdivisions"});
    const float size = positive("size", 2.0f);
    const int n = count("subdivisions", 1, 1);
    check(double(n + 1) * (n + 1), 2.0 * n * n);
    return make_plane(size, n);
  }
  if (kind == "torus") {
    keys({"major", "minor", "slices", "rings"});
    const float major = positive("major", 1.0f), minor = positive("minor", 0.25f);
    const int slices = count("slices", 48, 3), rings = count("rings", 24, 3);
    check(double(slices + 1) * (rings + 1), 2.0 * slices * rings);
    return make_torus(major, minor, slices, rings);
  }
  if (kind == "teapot") {
    keys({"subdivisions"});
    const int n = count("subdivisions", 8, 1);
    check(32.0 * (n + 1) * (n + 1), 64.0 * n * n);
    return make_teapot(n);
  }
  if (kind == "revolve") {
    keys({"profile", "curve", "segments", "samples", "angle", "creaseAngle"});
    Profile profile;
    if (j.contains("curve"))
      profile.curve = r.choice<Profile::Curve>(j["curve"], path + ".curve",
                                               {{"polyline", Profile::Curve::polyline},
                                                {"bezier", Profile::Curve::bezier},
                                                {"bspline", Profile::Curve::bspline}});
    if (!j.contains("profile")) r.fail(path, "missing key 'profile' (a list of [r, z] points)");
    const Json& points = j["profile"];
    const std::string pp = path + ".profile";
    if (!points.is_array()) r.fail(pp, std::string("expected an array of [r, z] points, found ") + type_name(points));
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto v = r.numbers(points[i], Reader::index(pp, i), 2, 2);
      if (v[0] < 0.0f)
        r.fail(Reader::index(pp, i) + "[0]", "r must be >= 0 (the half-plane), found " + Reader::format(v[0]));
      profile.points.emplace_back(v[0], v[1]);
    }
    const int segments = count("segments", 32, 1);
    profile.samples = count("samples", 16, 1);
    const float angle = j.contains("angle") ? r.number(j["angle"], path + ".angle") : 360.0f;
    if (!(angle > 0.0f && angle <= 360.0f))
      r.fail(path + ".angle", "must be in (0, 360], found " + Reader::format(angle));
    if (j.contains("creaseAngle")) {
      profile.crease_angle = r.number(j["creaseAngle"], path + ".creaseAngle");
      if (!(profile.crease_angle >= 0.0f && profile.crease_angle <= 180.0f))
        r.fail(path + ".creaseAngle", "must be in [0, 180] degrees, found " + Reader::format(profile.crease_angle));
    }
    check(2.0 * double(profile.points.size()) * profile.samples * (segments + 1),
          4.0 * double(profile.points.size()) * profile.samples * segments);
    try {
      return make_revolve(profile, segments, angle);
    } catch (const std::invalid_argument& e) {
      r.fail(pp, e.what());
    }
  }
  keys({"radius", "height", "slices", "caps"});  // cylinder, cone
  const float radius = positive("radius", 1.0f), height = positive("height", 2.0f);
  const int slices = count("slices", 32, 3);
  const bool caps = flag("caps", true);
  check(4.0 * (slices + 2), 4.0 * slices);
  return kind == "cylinder" ? make_cylinder(radius, height, slices, caps) : make_cone(radius, height, slices, caps);
}

}  // namespace glint::scene_io
