// The pixel probe: the lecture's variables at one pixel, computed with the
// library's own functions (eye_from_world, normal_matrix, shade_terms, ...)
// the way the renderer feeds them: per pixel for phong, per vertex for
// gouraud, per face for flat.
#include "render/probe.hpp"

#include "glint/render.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>

namespace glint {
namespace {

using Json = nlohmann::json;

Json json_vec(Vec3 v) { return {json_number(v.x), json_number(v.y), json_number(v.z)}; }

// The frontmost triangle at the pixel's center, as GL_LESS depth testing
// keeps it: found by the same transforms the renderer applies.
struct Hit {
  std::size_t object = 0;
  std::size_t triangle = 0;
  Vec3 weights{0.0f};  // perspective-correct barycentric weights of the three corners
  float depth = std::numeric_limits<float>::infinity();
  bool front = true;
};

std::optional<Hit> find_hit(const Scene& scene, int x, int y) {
  const float aspect = static_cast<float>(scene.width) / static_cast<float>(scene.height);
  const Mat4 view = eye_from_world(scene.camera), projection = clip_from_eye(scene.camera, aspect);
  // The pixel's center in window coordinates (GL's origin at the bottom left).
  const float wx = static_cast<float>(x) + 0.5f, wy = static_cast<float>(scene.height - y) - 0.5f;
  std::optional<Hit> best;
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Mesh& mesh = *scene.objects[o].mesh;
    const Mat4 clip_from_object = projection * view * world_from_object(scene.objects[o].transform);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      Vec4 c[3];
      Vec3 w[3];
      bool visible = true;
      for (int k = 0; k < 3; ++k) {
        c[k] = clip_from_object * Vec4(mesh.positions[mesh.indices[t + k]], 1.0f);
        if (!(c[k].w > 0.0f)) visible = false;  // behind the eye: not probed
        w[k] = Vec3((c[k].x / c[k].w * 0.5f + 0.5f) * static_cast<float>(scene.width),
                    (c[k].y / c[k].w * 0.5f + 0.5f) * static_cast<float>(scene.height), c[k].z / c[k].w);
      }
      if (!visible) continue;
      const auto edge = [](Vec3 a, Vec3 b, float px, float py) { return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x); };
      const float area = edge(w[0], w[1], w[2].x, w[2].y);
      if (area == 0.0f) continue;
      const float l0 = edge(w[1], w[2], wx, wy) / area, l1 = edge(w[2], w[0], wx, wy) / area,
                  l2 = edge(w[0], w[1], wx, wy) / area;
      if (l0 < 0.0f || l1 < 0.0f || l2 < 0.0f) continue;
      const float depth = l0 * w[0].z + l1 * w[1].z + l2 * w[2].z;
      if (depth < -1.0f || depth > 1.0f || (best && !(depth < best->depth))) continue;
      const Vec3 p(l0 / c[0].w, l1 / c[1].w, l2 / c[2].w);
      best = Hit{o, t / 3, p / (p.x + p.y + p.z), depth, area > 0.0f};
    }
  }
  return best;
}

// What one light does at an eye-space point with unit normal N (already
// turned towards the viewer's side for a back face).
Json light_at(const Light& light, IlluminationModel model, const Material& m, const LightModel& lm, Vec3 position,
              Vec3 normal) {
  const Vec3 v = to_viewer(position, lm);
  const Vec3 to_light = light.position.w == 0.0f ? glm::normalize(Vec3(light.position))
                                                 : glm::normalize(Vec3(light.position) / light.position.w - position);
  const float distance = light.position.w == 0.0f ? 0.0f : glm::length(Vec3(light.position) / light.position.w - position);
  const float att = attenuation(light, distance), spot = spot_factor(light, to_light);
  const float n_dot_l = glm::dot(normal, to_light);
  const float b = n_dot_l > 0.0f ? 1.0f : 0.0f;
  Json j = {{"L", json_vec(to_light)},   {"NdotL", json_number(n_dot_l)}, {"B", json_number(b)},
            {"attenuation", json_number(att)}, {"spot", json_number(spot)}, {"distance", json_number(distance)}};
  if (model == IlluminationModel::phong) {
    const Vec3 r = 2.0f * n_dot_l * normal - to_light;
    j["R"] = json_vec(r);
    j["RdotV"] = json_number(glm::dot(r, v));
    j["fs"] = json_number(phong_specular(normal, to_light, v, m.shininess));
  } else {
    const Vec3 h = glm::normalize(to_light + v);
    j["H"] = json_vec(h);
    j["NdotH"] = json_number(glm::dot(normal, h));
    j["fs"] = json_number(blinn_phong_specular(normal, to_light, v, m.shininess));
  }
  // This light's terms alone: the equation with only it in the scene.
  const ShadeTerms alone = shade_terms(model, m, std::span<const Light>(&light, 1), LightModel{.ambient = Color(0.0f),
                                       .local_viewer = lm.local_viewer, .two_sided = lm.two_sided,
                                       .separate_specular = lm.separate_specular}, position, normal);
  j["ambient"] = json_vec(alone.ambient);
  j["diffuse"] = json_vec(alone.diffuse);
  j["specular"] = json_vec(alone.specular);
  return j;
}

// Every variable of the equation at one point: N, V, each light, each term.
Json point_at(const Scene& scene, const std::vector<Light>& lights, const Material& m, Vec3 position, Vec3 normal) {
  const ShadeTerms terms = shade_terms(scene.model, m, lights, scene.light_model, position, normal);
  const LitColor lit = lit_color(terms, scene.light_model);
  Json per_light = Json::array();
  for (const Light& l : lights) per_light.push_back(light_at(l, scene.model, m, scene.light_model, position, normal));
  const Vec3 global = Vec3(m.ambient) * Vec3(scene.light_model.ambient);
  return {{"P", json_vec(position)},
          {"N", json_vec(normal)},
          {"V", json_vec(to_viewer(position, scene.light_model))},
          {"lights", per_light},
          {"emission", json_vec(terms.emission)},
          {"globalAmbient", json_vec(global)},
          {"lightsAmbient", json_vec(terms.ambient - global)},
          {"diffuse", json_vec(terms.diffuse)},
          {"specular", json_vec(terms.specular)},
          {"sum", json_vec(terms.sum())},
          {"color", json_vec(Vec3(lit.combined()))}};
}

}  // namespace

nlohmann::json json_number(float v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  for (int digits = 1;; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(v));
    if (std::strtof(buf, nullptr) == v || digits == 9) return Json::parse(buf);
  }
}
Json probe(const Scene& scene, const Image& image, int x, int y) {
  Json out = {{"x", x}, {"y", y}, {"shading", std::string(to_string(scene.shading))},
              {"model", std::string(to_string(scene.model))}};
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) {
    out["hit"] = false;
    return out;
  }
  const std::uint8_t* px = image.pixel(x, y);
  out["pixel"] = {px[0], px[1], px[2]};
  const std::optional<Hit> hit = find_hit(scene, x, y);
  out["hit"] = hit.has_value();
  if (!hit) return out;
  const Object& object = scene.objects[hit->object];
  const Mesh& mesh = *object.mesh;
  const Mat4 eye_from_object = eye_from_world(scene.camera) * world_from_object(object.transform);
  const Mat3 normals = normal_matrix(eye_from_object);
  const bool back = !hit->front && scene.light_model.two_sided;
  std::vector<Light> lights = eye_space_lights(scene);
  std::size_t run = 0;  // the usemtl run of the triangle, where the object has them
  if (!object.run_materials.empty())
    while (run + 1 < mesh.runs.size() && hit->triangle >= mesh.runs[run + 1].first_triangle) ++run;
  Material m = object.material_of(run, back);
  // In spectral color, the RGB material and lights that hold the spectral
  // integrals, as the renderer lights them (glint::spectral_lighting).
  Scene lit_scene;
  lit_scene.model = scene.model;
  lit_scene.light_model = scene.light_model;
  if (scene.color == ColorMode::spectral) {
    SpectralLighting lit = spectral_lighting(m, lights, scene.light_model);
    m = lit.material, lights = std::move(lit.lights), lit_scene.light_model = lit.light_model;
  }
  const float side = back ? -1.0f : 1.0f;
  out["object"] = hit->object;
  out["triangle"] = hit->triangle;
  out["front"] = hit->front;
  out["weights"] = json_vec(hit->weights);

  Vec3 p[3], n[3];
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t i = mesh.indices[3 * hit->triangle + k];
    p[k] = Vec3(eye_from_object * Vec4(mesh.positions[i], 1.0f));
    const Vec3 t = normals * mesh.normals[i];  // GL_NORMALIZE
    n[k] = glm::length(t) > 0.0f ? t / glm::length(t) : t;
  }
  const Vec3 w = hit->weights;
  if (scene.shading == Shading::flat) {
    const Vec3 o0 = mesh.positions[mesh.indices[3 * hit->triangle]], o1 = mesh.positions[mesh.indices[3 * hit->triangle + 1]],
               o2 = mesh.positions[mesh.indices[3 * hit->triangle + 2]];
    const Vec3 face = normals * glm::cross(o1 - o0, o2 - o0);
    const Vec3 normal = glm::length(face) > 0.0f ? face / glm::length(face) : Vec3(0.0f, 0.0f, 1.0f);
    const Vec3 centroid = Vec3(eye_from_object * Vec4((o0 + o1 + o2) / 3.0f, 1.0f));
    out["face"] = point_at(lit_scene, lights, m, centroid, side * normal);
    out.update(out["face"]);  // its variables at the top level too
  } else if (scene.shading == Shading::gouraud) {
    // Each corner's clamped colors, primary and secondary interpolated apart
    // and summed at the pixel (GL_COLOR_SUM).
    Json corners = Json::array();
    LitColor at_pixel{Color(0.0f), Vec3(0.0f)};
    for (int k = 0; k < 3; ++k) {
      corners.push_back(point_at(lit_scene, lights, m, p[k], side * n[k]));
      const LitColor lit = shade(scene.model, m, lights, lit_scene.light_model, p[k], side * n[k]);
      at_pixel.primary += w[k] * lit.primary;
      at_pixel.secondary += w[k] * lit.secondary;
    }
    out["vertices"] = corners;
    out["color"] = json_vec(Vec3(at_pixel.combined()));
  } else {
    const Vec3 position = w.x * p[0] + w.y * p[1] + w.z * p[2];
    const Vec3 interpolated = w.x * n[0] + w.y * n[1] + w.z * n[2];
    const float len = glm::length(interpolated);
    const Vec3 normal = side * (len > 0.0f ? interpolated / len : interpolated);
    out["point"] = point_at(lit_scene, lights, m, position, normal);
    out.update(out["point"]);  // its variables at the top level too
  }
  return out;
}

}  // namespace glint
