// The pixel probe: the lecture's variables at one pixel, computed with the
// library's own functions (eye_from_world, normal_matrix, shade_terms, ...)
// the way the renderer feeds them: per pixel for phong, per vertex for
// gouraud, per face for flat.
#include "render/probe.hpp"

#include "glint/mesh.hpp"
#include "glint/render.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>

namespace glint {
namespace {

using Json = nlohmann::json;

Json json_vec(Vec3 v) { return {json_number(v.x), json_number(v.y), json_number(v.z)}; }

// A number of a worked equation: four significant digits, no "-0".
std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", static_cast<double>(v) + 0.0);
  return buf;
}
// A color of a worked equation: one number where the channels agree, else (r, g, b).
std::string num(Vec3 v) {
  if (v.x == v.y && v.y == v.z) return num(v.x);
  return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}

// One term of the equation worked out: "names = values = result", each
// factor in the order the names give them, multiplied channel by channel.
struct Factor {
  std::string name;
  Vec3 value;
};
Json worked(const std::string& term, const std::vector<Factor>& factors) {
  std::string names, values;
  Vec3 product(1.0f);
  Json parts = Json::array();
  for (const Factor& f : factors) {
    names += (names.empty() ? "" : " · ") + f.name;
    values += (values.empty() ? "" : " · ") + num(f.value);
    product *= f.value;
    parts.push_back({{"name", f.name}, {"value", json_vec(f.value)}});
  }
  return {{"text", term + " = " + names + " = " + values + " = " + num(product)},
          {"factors", parts},
          {"value", json_vec(product)}};
}

// The frontmost triangle at the pixel's center, as GL_LESS depth testing
// keeps it: found by the same transforms the renderer applies.
struct Hit {
  std::size_t object = 0;
  std::size_t triangle = 0;
  Vec3 weights{0.0f};  // perspective-correct barycentric weights of the three corners
  float depth = std::numeric_limits<float>::infinity();
  bool front = true;
  std::array<Vec2, 3> corners{};  // in pixels, y down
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
      best = Hit{o, t / 3, p / (p.x + p.y + p.z), depth, area > 0.0f,
                 {Vec2(w[0].x, float(scene.height) - w[0].y), Vec2(w[1].x, float(scene.height) - w[1].y),
                  Vec2(w[2].x, float(scene.height) - w[2].y)}};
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
  const bool positional = light.position.w != 0.0f, spotlight = positional && light.spot_cutoff != 180.0f;
  // The angle between the spot axis S and the direction from the light to the point.
  const float spot_angle =
      glm::length(light.spot_direction) > 0.0f
          ? glm::degrees(std::acos(std::clamp(glm::dot(-to_light, glm::normalize(light.spot_direction)), -1.0f, 1.0f)))
          : 0.0f;
  Json j = {{"L", json_vec(to_light)},   {"NdotL", json_number(n_dot_l)}, {"B", json_number(b)},
            {"attenuation", json_number(att)}, {"spot", json_number(spot)},
            {"distance", positional ? json_number(distance) : Json(nullptr)},
            {"spotAngle", spotlight ? json_number(spot_angle) : Json(nullptr)},
            {"light",
             {{"position", {json_number(light.position.x), json_number(light.position.y),
                            json_number(light.position.z), json_number(light.position.w)}},
              {"ambient", json_vec(light.ambient)},
              {"diffuse", json_vec(light.diffuse)},
              {"specular", json_vec(light.specular)},
              {"attenuation", {json_number(light.constant_attenuation), json_number(light.linear_attenuation),
                               json_number(light.quadratic_attenuation)}},
              {"spotDirection", json_vec(light.spot_direction)},
              {"spotCutoff", json_number(light.spot_cutoff)},
              {"spotExponent", json_number(light.spot_exponent)}}}};
  float fs = 0.0f;
  std::string fs_text;
  if (model == IlluminationModel::phong) {
    const Vec3 r = 2.0f * n_dot_l * normal - to_light;
    fs = phong_specular(normal, to_light, v, m.shininess);
    j["R"] = json_vec(r);
    j["RdotV"] = json_number(glm::dot(r, v));
    fs_text = "f_s = max(R·V, 0)^n_s = " + num(std::max(glm::dot(r, v), 0.0f)) + "^" + num(m.shininess) + " = " + num(fs);
  } else {
    const Vec3 h = glm::normalize(to_light + v);
    fs = blinn_phong_specular(normal, to_light, v, m.shininess);
    j["H"] = json_vec(h);
    j["NdotH"] = json_number(glm::dot(normal, h));
    fs_text = "f_s = max(N·H, 0)^n_s = " + num(std::max(glm::dot(normal, h), 0.0f)) + "^" + num(m.shininess) + " = " + num(fs);
  }
  j["fs"] = json_number(fs);
  // The attenuation and spot factor worked out.
  std::string att_text = "att = 1 (a directional light)";
  if (positional)
    att_text = "att = 1 / (a + b r + c r²) = 1 / (" + num(light.constant_attenuation) + " + " +
               num(light.linear_attenuation) + " · " + num(distance) + " + " + num(light.quadratic_attenuation) + " · " +
               num(distance) + "²) = " + num(att);
  std::string spot_text = "spot = 1 (no spotlight)";
  if (spotlight)
    spot_text = spot_angle > light.spot_cutoff
                    ? "spot = 0 (" + num(spot_angle) + "° from the axis, outside the cutoff " + num(light.spot_cutoff) + "°)"
                    : "spot = max(−L·S, 0)^e = cos(" + num(spot_angle) + "°)^" + num(light.spot_exponent) + " = " + num(spot);
  // The light's three terms, each worked out; zero where the model leaves it out.
  const bool ambient_on = model != IlluminationModel::emissive;
  const bool diffuse_on = ambient_on && model != IlluminationModel::ambient;
  const bool specular_on = diffuse_on && model != IlluminationModel::lambert;
  const Vec3 ka = ambient_on ? Vec3(m.ambient) : Vec3(0.0f), kd = diffuse_on ? Vec3(m.diffuse) : Vec3(0.0f),
             ks = specular_on ? Vec3(m.specular) : Vec3(0.0f);
  j["worked"] = {
      {"attenuation", att_text},
      {"spot", spot_text},
      {"fs", fs_text},
      {"ambient", worked("ambient", {{"att", Vec3(att)}, {"spot", Vec3(spot)}, {"k_a", ka}, {"I_La", Vec3(light.ambient)}})},
      {"diffuse", worked("diffuse", {{"k_d", kd}, {"I_Ld", Vec3(light.diffuse)}, {"B", Vec3(b)},
                                     {"(N·L)", Vec3(std::max(n_dot_l, 0.0f))}, {"att", Vec3(att)}, {"spot", Vec3(spot)}})},
      {"specular", worked("specular", {{"k_s", ks}, {"I_Ls", Vec3(light.specular)}, {"B", Vec3(b)}, {"f_s", Vec3(fs)},
                                       {"att", Vec3(att)}, {"spot", Vec3(spot)}})}};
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
  const Vec3 global = scene.model == IlluminationModel::emissive ? Vec3(0.0f)
                                                                 : Vec3(m.ambient) * Vec3(scene.light_model.ambient);
  // The sum worked out, then its clamp and the byte it is drawn as.
  const Vec3 sum = terms.sum(), color = Vec3(lit.combined());
  std::string sum_text = "I = k_e + k_a I_La", values = num(Vec3(terms.emission)) + " + " + num(global);
  for (std::size_t l = 0; l < lights.size(); ++l) {
    const std::string j = std::to_string(l);
    sum_text += " + ambient_" + j + " + diffuse_" + j + " + specular_" + j;
    for (const char* term : {"ambient", "diffuse", "specular"}) {
      const Json& v = per_light[l]["worked"][term]["value"];
      values += " + " + num(Vec3(v[0].get<float>(), v[1].get<float>(), v[2].get<float>()));
    }
  }
  const auto byte = [](float c) { return static_cast<int>(std::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f); };
  const Json worked_sum = {
      {"sum", sum_text + " = " + values + " = " + num(sum)},
      {"clamp", std::string("clamp(I, 0, 1) = ") + num(color) +
                    (scene.light_model.separate_specular ? " (primary and specular clamped apart, then summed)" : "")},
      {"byte", "round(255 · " + num(color) + ") = " + std::to_string(byte(color.x)) + " " + std::to_string(byte(color.y)) +
                   " " + std::to_string(byte(color.z))}};
  return {{"P", json_vec(position)},
          {"space", "eye"},
          {"material",
           {{"emission", json_vec(Vec3(m.emission))},
            {"ambient", json_vec(Vec3(m.ambient))},
            {"diffuse", json_vec(Vec3(m.diffuse))},
            {"specular", json_vec(Vec3(m.specular))},
            {"shininess", json_number(m.shininess)}}},
          {"globalAmbientLight", json_vec(Vec3(scene.light_model.ambient))},
          {"worked", worked_sum},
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

// On a surface of revolution: the profile parameter t and angle theta of
// the probed point, r(t), z(t), r'(t), z'(t), and the normal the lecture
// derives from them, N along (z' cos theta, z' sin theta, -r'), in object and
// eye space, beside the renderer's N.
Json revolve_at(const Profile& profile, const Mesh& mesh, std::size_t triangle, Vec3 w, const Mat4& eye_from_object,
                Vec3 renderer_normal) {
  Vec3 o(0.0f);
  for (int k = 0; k < 3; ++k) o += w[k] * mesh.positions[mesh.indices[3 * triangle + k]];
  float theta = std::atan2(o.y, o.x);
  if (theta < 0.0f) theta += 2.0f * std::numbers::pi_v<float>;
  const ProfilePoint at = profile_point(profile, Vec2(std::hypot(o.x, o.y), o.z));
  const float dr = at.derivative.x, dz = at.derivative.y;
  Vec3 n_object = at.orientation * Vec3(dz * std::cos(theta), dz * std::sin(theta), -dr);
  n_object = glm::length(n_object) > 0.0f ? glm::normalize(n_object) : n_object;
  Vec3 n_eye = normal_matrix(eye_from_object) * n_object;
  n_eye = glm::length(n_eye) > 0.0f ? glm::normalize(n_eye) : n_eye;
  const float angle = glm::degrees(std::acos(std::clamp(glm::dot(n_eye, renderer_normal), -1.0f, 1.0f)));
  return {{"t", json_number(at.t)},
          {"theta", json_number(glm::degrees(theta))},
          {"r", json_number(at.point.x)},
          {"z", json_number(at.point.y)},
          {"dr", json_number(dr)},
          {"dz", json_number(dz)},
          {"Nobject", json_vec(n_object)},
          {"N", json_vec(n_eye)},
          {"rendererN", json_vec(renderer_normal)},
          {"angleToRenderer", json_number(angle)},
          {"worked", "N ∝ (z′ cos θ, z′ sin θ, −r′) = (" + num(dz) + " · " + num(std::cos(theta)) + ", " + num(dz) +
                         " · " + num(std::sin(theta)) + ", " + num(-dr) + ") → " + num(n_object) + " (object), " +
                         num(n_eye) + " (eye)"}};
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
    const Vec3 color = Vec3(at_pixel.combined());
    out["color"] = json_vec(color);
    std::string names, values;
    for (int k = 0; k < 3; ++k) {
      const Json& c = corners[static_cast<std::size_t>(k)]["color"];
      names += std::string(k ? " + " : "") + "w" + std::to_string(k) + " c" + std::to_string(k);
      values += std::string(k ? " + " : "") + num(w[k]) + " · " +
                num(Vec3(c[0].get<float>(), c[1].get<float>(), c[2].get<float>()));
    }
    const auto byte = [](float c) { return static_cast<int>(std::clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f); };
    out["worked"] = {{"interpolation", "c = " + names + " = " + values + " = " + num(color)},
                     {"byte", "round(255 · " + num(color) + ") = " + std::to_string(byte(color.x)) + " " +
                                  std::to_string(byte(color.y)) + " " + std::to_string(byte(color.z))}};
    // The triangle's corners on the screen (y down, as the image's rows), for the page's marker.
    Json corners_px = Json::array();
    for (const Vec2& c : hit->corners) corners_px.push_back({json_number(c.x), json_number(c.y)});
    out["corners"] = corners_px;
  } else {
    const Vec3 position = w.x * p[0] + w.y * p[1] + w.z * p[2];
    const Vec3 interpolated = w.x * n[0] + w.y * n[1] + w.z * n[2];
    const float len = glm::length(interpolated);
    const Vec3 normal = side * (len > 0.0f ? interpolated / len : interpolated);
    out["point"] = point_at(lit_scene, lights, m, position, normal);
    out.update(out["point"]);  // its variables at the top level too
    if (scene.shading == Shading::normals) {
      // The drawn color is N as RGB, (N + 1) / 2, not the lit color.
      const Vec3 drawn = 0.5f * normal + 0.5f;
      out["color"] = json_vec(drawn);
      out["worked"] = {{"normals", "color = (N + 1) / 2 = " + num(drawn)}};
    }
    if (mesh.profile) out["revolve"] = revolve_at(*mesh.profile, mesh, hit->triangle, w, eye_from_object, normal * side);
  }
  return out;
}

}  // namespace glint
