// Scene files (version 1 of the contract in the README): parsed and fully
// validated into plain structs; every error is found here.
#pragma once

#include "glint/error.hpp"
#include "glint/mesh.hpp"
#include "glint/shading.hpp"
#include "glint/spectral.hpp"

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// The camera: gluLookAt, then gluPerspective or glOrtho.
struct Camera {
  Vec3 eye{0.0f, 0.0f, 5.0f};                // gluLookAt eye, world space
  Vec3 target{0.0f, 0.0f, 0.0f};             // gluLookAt center
  Vec3 up{0.0f, 1.0f, 0.0f};                 // gluLookAt up, not parallel to target - eye
  float fovy = 45.0f;                        // vertical field of view, degrees, (0, 180)
  std::optional<float> orthographic_height;  // set: glOrtho with this height instead
  float near_plane = 0.1f;                   // clip distance > 0 (perspective)
  float far_plane = 100.0f;                  // clip distance > near
};

// How colors are interpolated across a triangle.
enum class Shading {
  flat,     // one color per triangle: the face normal lit at the centroid
  gouraud,  // lit at the vertices, clamped colors interpolated
  phong,    // position and normal interpolated, normal renormalized, lit per pixel
  normals,  // a debug view: phong's per-pixel normal N (eye space) shown as RGB = (N + 1) / 2
};
std::string_view to_string(Shading shading) noexcept;
std::optional<Shading> shading_from_string(std::string_view name) noexcept;

// Where a light's position and spot direction are given.
enum class LightSpace {
  world,  // set after the camera (glLight after gluLookAt)
  eye,    // fixed to the camera (glLight before gluLookAt)
};

// A light as the scene file gives it.
struct SceneLight {
  Light light;  // position and spot direction in `space`
  LightSpace space = LightSpace::world;
  // The lecture's single I_L: it multiplies the light's ambient, diffuse and
  // specular colors (and spectra) when the scene is lit (eye_space_lights).
  float intensity = 1.0f;
};

// One step of an object's transform, applied as the matching GL call.
struct TransformStep {
  enum class Kind { translate, rotate, scale, matrix } kind = Kind::translate;
  std::array<float, 16> values{};  // translate/scale: x,y,z; rotate: degrees,x,y,z; matrix: row-major
};

// One drawn object.
struct Object {
  std::shared_ptr<const Mesh> mesh;      // object-space geometry
  Material material;                     // front material
  Material back_material;                // used for back faces with two-sided lighting
  std::vector<TransformStep> transform;  // glTranslate/glRotate/glScale/glMultMatrix, in order
  // Where the mesh has runs (OBJ usemtl) and the object names no material:
  // each run's front and back material, one per mesh->runs. Empty: `material`
  // and `back_material` for every triangle.
  std::vector<Material> run_materials, run_back_materials;
  // Which colors of the material the mesh's vertex colors stand for, on each
  // side, as GL_COLOR_MATERIAL with GL_AMBIENT_AND_DIFFUSE tracks the current
  // color: set where the mesh has colors and the object names no material
  // (backMaterial: no back material) of its own.
  struct ColorMaterial {
    bool ambient = false, diffuse = false;
    bool any() const noexcept { return ambient || diffuse; }
  };
  ColorMaterial color_material, back_color_material;

  // The front or back material of run `run` (0 where the mesh has no runs).
  const Material& material_of(std::size_t run, bool back) const noexcept {
    if (run_materials.empty()) return back ? back_material : material;
    return back ? run_back_materials[run] : run_materials[run];
  }
};

// A whole scene, everything a render needs.
struct Scene {
  int width = 640;                           // image width, pixels >= 1
  int height = 480;                          // image height, pixels >= 1
  Color background{0.0f, 0.0f, 0.0f, 1.0f};  // clear color
  Camera camera;
  IlluminationModel model = IlluminationModel::blinn_phong;
  Shading shading = Shading::phong;
  ColorMode color = ColorMode::rgb;  // per RGB channel, or per wavelength
  // Samples a pixel: 1, or 4 for OpenGL's multisampling (coverage and depth
  // at the 4 standard positions, shading once per pixel at its center).
  int samples = 1;
  LightModel light_model;
  std::vector<SceneLight> lights;  // any number
  std::vector<Object> objects;
};

// Reads and validates a scene file, loading the meshes it names (relative to
// the file). Throws InputError naming the file, line:col or JSON path.
// Each mesh may take at most max_mesh_bytes.
Scene load_scene(const std::filesystem::path& path, Warnings* warnings = nullptr,
                 std::size_t max_mesh_bytes = SIZE_MAX);

// The same from text already in memory; `file` names it in errors and is the
// base of relative mesh paths.
Scene parse_scene(const std::string& text, const std::filesystem::path& file, Warnings* warnings = nullptr,
                  std::size_t max_mesh_bytes = SIZE_MAX);

// A change to a scene file before it is read: the value at a JSON path
// (`objects[0].material.shininess`, `lights[1].spotCutoff`, `model`) replaced.
struct SceneOverride {
  std::string path;   // keys joined by '.', array elements as [i]; missing object keys are created
  std::string value;  // JSON text (40, [1,0,0], true, "x"), or else taken as a bare string (phong)
};

// `PATH=VALUE` as a SceneOverride; throws InputError when there is no '='.
SceneOverride parse_override(const std::string& assignment);

// Meshes already loaded, by file and normal options, and generated shapes by
// their parameters, for reading many variants of one scene without loading or
// making its meshes again.
struct MeshCache {
  std::map<std::pair<std::filesystem::path, std::string>, std::shared_ptr<const Mesh>> meshes;
  // Where set, mesh files not in `meshes` are loaded by this instead of
  // load_obj (with the same arguments): a cache shared between threads.
  std::function<std::shared_ptr<const Mesh>(const std::filesystem::path&, Warnings*, std::size_t max_bytes,
                                            const NormalOptions&)>
      load;
};

// load_scene and parse_scene with overrides applied, in order, to the file's
// JSON before validation: the result is exactly the scene of a file written
// with those values. A path that cannot be set (an index past the end, a key
// of a number) throws InputError naming it; a value the scene cannot take is
// reported by validation at its path, as in a file.
Scene load_scene(const std::filesystem::path& path, std::span<const SceneOverride> overrides,
                 Warnings* warnings = nullptr, std::size_t max_mesh_bytes = SIZE_MAX, MeshCache* cache = nullptr);
Scene parse_scene(const std::string& text, const std::filesystem::path& file, std::span<const SceneOverride> overrides,
                  Warnings* warnings = nullptr, std::size_t max_mesh_bytes = SIZE_MAX, MeshCache* cache = nullptr);

// A scene file's text; throws InputError when it cannot be read.
std::string read_scene_text(const std::filesystem::path& path);

// The built-in default scene: a torus and a sphere lit the lecture's way.
Scene default_scene();

// How a bare model is framed.
struct Framing {
  Vec3 up{0.0f, 1.0f, 0.0f};  // the model's up axis, a signed unit axis (+Y: OBJ's usual; +Z: CAD's)
  enum class View {
    iso,     // from in front, a little above and to the right
    front,   // along the model's front axis (+Z for +Y up; -Y for +Z up)
    back,    // from behind
    left,    // from the model's left
    right,   // from its right
    top,     // from above, its front at the bottom of the image
    bottom,  // from below, its front at the top
  } view = View::iso;
  float aspect = 16.0f / 9.0f;  // of the image the framing fills
};
std::optional<Framing::View> view_from_string(std::string_view name) noexcept;
// "+Z", "-x", "y" (a sign is optional): the axis, or nothing.
std::optional<Vec3> axis_from_string(std::string_view name) noexcept;

// Bare models without `vn` normals: faces meeting at more than this many
// degrees keep apart normals (a box keeps its edges, a tessellated curve
// stays smooth).
constexpr float model_crease_angle = 60.0f;

// A scene that frames a bare model: its bounding box fitted into the view
// (perspective, 40 degrees vertically), a headlight and a key light, its MTL
// materials (or a plastic one), 4x multisampled.
Scene scene_for_model(std::shared_ptr<const Mesh> mesh, const Framing& framing = {});

}  // namespace glint
