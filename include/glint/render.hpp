// The renderer: a scene in, pixels out, exactly as OpenGL 2.1 draws it.
// No global state: a render is a function of a scene and options, and any
// number of renders may run at once.
#pragma once

#include "glint/error.hpp"
#include "glint/image.hpp"
#include "glint/scene.hpp"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>

namespace glint {

using Mat3 = glm::mat3;
using Mat4 = glm::mat4;

// What a render may override in its scene, and its limits.
struct RenderOptions {
  std::optional<int> width;                       // overrides Scene::width (alone: the height keeps the scene's aspect)
  std::optional<int> height;                      // overrides Scene::height (alone: the width keeps the aspect)
  float scale = 1.0f;                             // both sides multiplied by this, after width and height
  std::optional<IlluminationModel> model;         // overrides Scene::model
  std::optional<Shading> shading;                 // overrides Scene::shading
  std::optional<ColorMode> color;                 // overrides Scene::color
  std::optional<int> samples;                     // overrides Scene::samples: 1 or 4
  bool srgb = false;                              // bytes encoded as GL_FRAMEBUFFER_SRGB does (srgb_byte)
  SpectralSampling spectral_sampling;             // the wavelengths of spectral color
  std::size_t max_memory = std::size_t{4} << 30;  // bytes the framebuffers may take
  int threads = 0;                                // 0: one per hardware thread
  const std::atomic<bool>* cancel = nullptr;      // when it turns true, the render throws Cancelled
};

// Milliseconds spent in each stage of one render.
struct RenderTimings {
  double geometry = 0;  // vertex transform and per-vertex lighting
  double binning = 0;   // clipping, triangle setup, culling, binning into tiles
  double raster = 0;    // rasterization and depth test
  double shading = 0;   // per-pixel interpolation and lighting
};

// The matrices of a scene's camera, as the GL calls build them.
Mat4 eye_from_world(const Camera& camera);                      // gluLookAt
Mat4 clip_from_eye(const Camera& camera, float aspect);         // gluPerspective or glOrtho
Mat4 world_from_object(const std::vector<TransformStep>& steps);  // glTranslate/... in order
Mat3 normal_matrix(const Mat4& eye_from_object);                // inverse transpose of the upper 3x3

// The light with its ambient, diffuse and specular colors (and spectra)
// multiplied by `intensity` (SceneLight::intensity).
Light with_intensity(const Light& light, float intensity);
// The enabled lights of a scene in eye space, as glLight stores them, each
// with its intensity applied.
std::vector<Light> eye_space_lights(const Scene& scene);

// The size of a render in pixels: the options' width and height where both
// are given; one alone, with the other side in the scene's aspect; neither,
// the scene's. Then each side times `scale`, rounded (at least 1 pixel).
// Throws InputError for a scale that is not positive and finite.
struct RenderSize {
  int width = 0, height = 0;
};
RenderSize render_size(const Scene& scene, const RenderOptions& options);

// Bytes of framebuffer a render of width x height needs.
std::size_t framebuffer_bytes(int width, int height) noexcept;

// Renders the scene. Throws InputError when the image would exceed max_memory
// or an object's mesh is malformed (normals not one per position, indices out
// of range), and Cancelled when options.cancel turns true.
Image render(const Scene& scene, const RenderOptions& options = {}, RenderTimings* timings = nullptr);

// Renders the scene as `render` does but without clamping: every color is the
// lighting equation's unclamped sum (per pixel for phong, per vertex then
// interpolated for gouraud, per face for flat), in linear floats. Where no
// color of the render clamps, rounding it to bytes gives `render`'s image.
FloatImage render_unclamped(const Scene& scene, const RenderOptions& options = {});

// A renderer that keeps its working buffers from one render to the next, for
// many frames or many scenes in a row. One Renderer renders one scene at a
// time; separate Renderers may run at once.
class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // As glint::render.
  Image render(const Scene& scene, const RenderOptions& options = {}, RenderTimings* timings = nullptr);
  // The same into `image`, reusing its memory.
  void render(const Scene& scene, const RenderOptions& options, Image& image, RenderTimings* timings = nullptr);
  // As glint::render_unclamped.
  FloatImage render_unclamped(const Scene& scene, const RenderOptions& options = {});

  struct Workspace;

 private:
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace glint
