// The GL matrix calls, one for one: gluLookAt, gluPerspective, glOrtho,
// glTranslate, glRotate, glScale, glMultMatrix.
#include "glint/render.hpp"
#include "glint/spectral.hpp"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace glint {

Mat4 eye_from_world(const Camera& camera) {
  return glm::lookAtRH(camera.eye, camera.target, camera.up);  // gluLookAt
}

Mat4 clip_from_eye(const Camera& camera, float aspect) {
  if (camera.orthographic_height) {
    const float h = *camera.orthographic_height / 2.0f;
    return glm::orthoRH_NO(-h * aspect, h * aspect, -h, h, camera.near_plane, camera.far_plane);
  }
  return glm::perspectiveRH_NO(glm::radians(camera.fovy), aspect, camera.near_plane,
                               camera.far_plane);  // gluPerspective
}

Mat4 world_from_object(const std::vector<TransformStep>& steps) {
  // Each call post-multiplies the current matrix: M = M * T, as in GL.
  Mat4 m(1.0f);
  for (const TransformStep& s : steps) {
    const auto& v = s.values;
    switch (s.kind) {
      case TransformStep::Kind::translate:
        m = glm::translate(m, Vec3(v[0], v[1], v[2]));
        break;
      case TransformStep::Kind::scale:
        m = glm::scale(m, Vec3(v[0], v[1], v[2]));
        break;
      case TransformStep::Kind::rotate:  // glRotate normalizes its axis
        m = glm::rotate(m, glm::radians(v[0]), glm::normalize(Vec3(v[1], v[2], v[3])));
        break;
      case TransformStep::Kind::matrix: {
        Mat4 t;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) t[c][r] = v[static_cast<std::size_t>(r * 4 + c)];  // row-major in the file
        m = m * t;
        break;
      }
    }
  }
  return m;
}

Mat3 normal_matrix(const Mat4& eye_from_object) { return glm::inverseTranspose(Mat3(eye_from_object)); }

Light with_intensity(const Light& light, float intensity) {
  if (intensity == 1.0f) return light;
  Light l = light;
  for (Color* c : {&l.ambient, &l.diffuse, &l.specular}) c->r *= intensity, c->g *= intensity, c->b *= intensity;
  if (l.spectra) {
    LightSpectra spectra = *l.spectra;
    for (std::optional<Spectrum>* s : {&spectra.ambient, &spectra.diffuse, &spectra.specular})
      if (*s)
        for (float& v : (*s)->value) v *= intensity;
    l.spectra = std::make_shared<const LightSpectra>(std::move(spectra));
  }
  return l;
}

std::vector<Light> eye_space_lights(const Scene& scene) {
  const Mat4 view = eye_from_world(scene.camera);
  std::vector<Light> lights;
  for (const SceneLight& s : scene.lights) {
    if (!s.light.enabled) continue;
    Light l = with_intensity(s.light, s.intensity);
    if (s.space == LightSpace::world) {
      // glLight transforms the position by the modelview, the spot direction by its upper 3x3.
      l.position = view * l.position;
      l.spot_direction = Mat3(view) * l.spot_direction;
    }
    lights.push_back(l);
  }
  return lights;
}

}  // namespace glint
