// Built-in scenes: the default one, and the framing of a bare model.
#include "glint/scene.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint {

Scene default_scene() {
  Scene scene;
  scene.width = 800;
  scene.height = 600;
  scene.background = {0.05f, 0.05f, 0.08f, 1.0f};
  scene.camera.eye = {0.0f, -6.0f, 3.5f};
  scene.camera.target = {0.0f, 0.0f, 0.2f};
  scene.camera.up = {0.0f, 0.0f, 1.0f};
  scene.camera.fovy = 40.0f;
  scene.light_model.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  scene.light_model.local_viewer = true;

  // A white key light from the upper left, a warm point light with distance
  // attenuation, and a blue spotlight from behind: the lecture's iteration 4.
  SceneLight key;
  key.light.position = {-0.5f, -0.6f, 1.0f, 0.0f};
  key.light.diffuse = {0.8f, 0.8f, 0.8f, 1.0f};
  SceneLight point;
  point.light.position = {3.0f, -2.0f, 2.5f, 1.0f};
  point.light.diffuse = point.light.specular = {1.0f, 0.8f, 0.6f, 1.0f};
  point.light.linear_attenuation = 0.05f;
  point.light.quadratic_attenuation = 0.02f;
  SceneLight spot;
  spot.light.position = {0.0f, 4.0f, 5.0f, 1.0f};
  spot.light.spot_direction = {0.0f, -4.0f, -5.0f};
  spot.light.spot_cutoff = 25.0f;
  spot.light.spot_exponent = 8.0f;
  spot.light.diffuse = spot.light.specular = {0.4f, 0.5f, 1.0f, 1.0f};
  scene.lights = {key, point, spot};

  // Plastic: medium n_s, k_d in its color, k_s white. Metal: large n_s, small
  // k_d and large k_s, both in the metal's color.
  Object torus;
  torus.mesh = std::make_shared<const Mesh>(make_torus(1.0f, 0.35f, 96, 48));
  torus.material = {.ambient = {0.6f, 0.1f, 0.1f, 1.0f},
                    .diffuse = {0.7f, 0.12f, 0.1f, 1.0f},
                    .specular = {0.5f, 0.5f, 0.5f, 1.0f},
                    .shininess = 40.0f};
  torus.back_material = torus.material;
  torus.transform = {{TransformStep::Kind::translate, {-1.0f, 0.3f, 0.35f}},
                     {TransformStep::Kind::rotate, {30.0f, 1.0f, 0.0f, 0.0f}}};
  Object sphere;
  sphere.mesh = std::make_shared<const Mesh>(make_sphere(0.9f, 96, 48));
  sphere.material = {.ambient = {0.25f, 0.2f, 0.07f, 1.0f},
                     .diffuse = {0.35f, 0.28f, 0.1f, 1.0f},
                     .specular = {0.8f, 0.7f, 0.35f, 1.0f},
                     .shininess = 90.0f};
  sphere.back_material = sphere.material;
  sphere.transform = {{TransformStep::Kind::translate, {1.4f, 0.6f, 0.9f}}};
  scene.objects = {torus, sphere};
  return scene;
}

std::optional<Framing::View> view_from_string(std::string_view name) noexcept {
  using View = Framing::View;
  constexpr std::pair<std::string_view, View> views[] = {
      {"iso", View::iso},     {"front", View::front}, {"back", View::back},    {"left", View::left},
      {"right", View::right}, {"top", View::top},     {"bottom", View::bottom}};
  for (const auto& [n, v] : views)
    if (n == name) return v;
  return std::nullopt;
}

std::optional<Vec3> axis_from_string(std::string_view name) noexcept {
  float sign = 1.0f;
  if (!name.empty() && (name[0] == '+' || name[0] == '-')) sign = name[0] == '-' ? -1.0f : 1.0f, name.remove_prefix(1);
  if (name.size() != 1) return std::nullopt;
  switch (name[0]) {
    case 'x':
    case 'X':
      return Vec3(sign, 0.0f, 0.0f);
    case 'y':
    case 'Y':
      return Vec3(0.0f, sign, 0.0f);
    case 'z':
    case 'Z':
      return Vec3(0.0f, 0.0f, sign);
  }
  return std::nullopt;
}

Scene scene_for_model(std::shared_ptr<const Mesh> mesh, const Framing& framing) {
  Scene scene;
  scene.width = 1920;
  scene.height = 1080;
  scene.samples = 4;  // a picture to keep: edges anti-aliased
  scene.background = {0.12f, 0.12f, 0.14f, 1.0f};
  Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const Vec3& p : mesh->positions)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) lo = glm::min(lo, p), hi = glm::max(hi, p);
  if (!(lo.x <= hi.x)) lo = hi = Vec3(0.0f);
  const Vec3 center = 0.5f * (lo + hi);
  float radius = 0.5f * glm::length(hi - lo);
  if (!(radius > 0.0f)) radius = 1.0f;

  // The model's frame: up as given, front the axis +Y-up models face (+Z)
  // turned with it (the shortest turn from +Y to up), right = up x front.
  const Vec3 up = framing.up;
  Vec3 front(0.0f, 0.0f, 1.0f);
  if (up.z > 0.5f) front = {0.0f, -1.0f, 0.0f};
  if (up.z < -0.5f) front = {0.0f, 1.0f, 0.0f};
  const Vec3 right = glm::cross(up, front);
  Vec3 towards_eye = glm::normalize(0.35f * right + 0.3f * up + front), camera_up = up;
  using View = Framing::View;
  switch (framing.view) {
    case View::iso:
      break;
    case View::front:
      towards_eye = front;
      break;
    case View::back:
      towards_eye = -front;
      break;
    case View::left:
      towards_eye = -right;
      break;
    case View::right:
      towards_eye = right;
      break;
    case View::top:
      towards_eye = up, camera_up = -front;
      break;
    case View::bottom:
      towards_eye = -up, camera_up = front;
      break;
  }

  // The bounding box's corners fitted into the frustum: the least distance
  // at which each corner is inside both fields of view, plus a margin.
  scene.camera.fovy = 40.0f;
  const float tan_y = std::tan(glm::radians(scene.camera.fovy / 2.0f)), tan_x = tan_y * framing.aspect;
  const Vec3 side = glm::normalize(glm::cross(-towards_eye, camera_up)), vertical = glm::cross(side, -towards_eye);
  float distance = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    const Vec3 d = corner - center;
    const float toward = glm::dot(d, towards_eye);
    distance = std::max(
        {distance, toward + std::fabs(glm::dot(d, vertical)) / tan_y, toward + std::fabs(glm::dot(d, side)) / tan_x});
  }
  distance = std::max(1.08f * distance, 1e-3f * radius);
  if (!(distance > 0.0f) || !std::isfinite(distance)) distance = 2.0f * radius / tan_y;
  scene.camera.eye = center + distance * towards_eye;
  scene.camera.target = center;
  scene.camera.up = camera_up;
  scene.camera.near_plane = std::max(distance - 1.5f * radius, distance * 0.01f);
  scene.camera.far_plane = distance + 1.5f * radius;

  // A headlight and a key light, both fixed to the camera.
  SceneLight headlight;
  headlight.space = LightSpace::eye;
  headlight.light.position = {0.0f, 0.0f, 1.0f, 0.0f};
  headlight.light.diffuse = {0.55f, 0.55f, 0.55f, 1.0f};
  headlight.light.specular = {0.3f, 0.3f, 0.3f, 1.0f};
  SceneLight key;
  key.space = LightSpace::eye;
  key.light.position = {-1.0f, 1.2f, 1.0f, 0.0f};
  key.light.diffuse = {0.6f, 0.6f, 0.6f, 1.0f};
  scene.lights = {headlight, key};
  scene.light_model.two_sided = true;  // models from the wild are not always closed or consistently wound

  Object object;
  const Material plastic{.ambient = {0.3f, 0.3f, 0.3f, 1.0f},
                         .diffuse = {0.75f, 0.75f, 0.72f, 1.0f},
                         .specular = {0.4f, 0.4f, 0.4f, 1.0f},
                         .shininess = 32.0f};
  object.material = mesh->material.value_or(plastic);
  object.back_material = object.material;
  for (const MeshRun& run : mesh->runs) object.run_materials.push_back(run.material.value_or(plastic));
  object.run_back_materials = object.run_materials;
  if (!mesh->colors.empty()) object.color_material = object.back_color_material = {true, true};
  object.mesh = std::move(mesh);
  scene.objects.push_back(std::move(object));
  return scene;
}

}  // namespace glint
