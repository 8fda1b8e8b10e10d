// Built-in scenes: the default one, and the framing of a bare model.
#include "glint/scene.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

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

Scene scene_for_model(std::shared_ptr<const Mesh> mesh) {
  Scene scene;
  scene.width = 1920;
  scene.height = 1080;
  scene.background = {0.12f, 0.12f, 0.14f, 1.0f};
  Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const Vec3& p : mesh->positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  if (mesh->positions.empty()) lo = hi = Vec3(0.0f);
  const Vec3 center = 0.5f * (lo + hi);
  float radius = 0.0f;
  for (const Vec3& p : mesh->positions) radius = std::max(radius, glm::length(p - center));
  if (!(radius > 0.0f)) radius = 1.0f;

  // Frame the bounding sphere: it fits the vertical field of view, from a
  // little above and in front (+z, OBJ's usual forward).
  scene.camera.fovy = 40.0f;
  const float distance = 1.1f * radius / std::sin(glm::radians(scene.camera.fovy / 2.0f));
  const Vec3 direction = glm::normalize(Vec3(0.35f, 0.3f, 1.0f));
  scene.camera.eye = center + distance * direction;
  scene.camera.target = center;
  scene.camera.up = {0.0f, 1.0f, 0.0f};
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
  object.mesh = std::move(mesh);
  scene.objects.push_back(std::move(object));
  return scene;
}

}  // namespace glint
