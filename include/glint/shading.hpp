// The lighting equation of OpenGL 2.1 fixed-function lighting (spec 2.14.1) and
// the lecture's iterations of it: pure functions over small types, no I/O.
//
//   I = k_e + k_a I_La
//       + sum_j att_j spot_j [ k_a I_La,j + B_j ( k_d I_Ld,j (N.L_j) + k_s I_Ls,j f_s ) ]
//
// with f_s = (N.H)^n_s (Blinn-Phong, OpenGL's own) or (R.V)^n_s (Phong).
// Everything here is in eye space: the camera at the origin looking down -z.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <memory>
#include <optional>
#include <span>
#include <string_view>

namespace glint {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Color = glm::vec4;  // linear RGBA, any real value (GL allows <0 and >1)

// Colors given as spectra, for spectral scenes (glint/spectral.hpp).
struct Spectrum;
struct MaterialSpectra;
struct LightSpectra;
struct Texture;  // glint/texture.hpp

// The illumination model: the lecture's iterations, each including the ones before.
enum class IlluminationModel {
  emissive,     // I = k_e
  ambient,      // + k_a I_La (+ per-light ambient)
  lambert,      // + k_d I_Ld B (N.L)
  blinn_phong,  // + k_s I_Ls B (N.H)^n_s
  phong,        // + k_s I_Ls B (R.V)^n_s, R = 2(N.L)N - L
};

// The scene-file name of a model (`"blinn-phong"`), and back.
std::string_view to_string(IlluminationModel model) noexcept;
std::optional<IlluminationModel> illumination_model_from_string(std::string_view name) noexcept;

// glMaterial: one side's material, with OpenGL's defaults.
struct Material {
  Color emission{0.0f, 0.0f, 0.0f, 1.0f};  // k_e, GL_EMISSION
  Color ambient{0.2f, 0.2f, 0.2f, 1.0f};   // k_a, GL_AMBIENT
  Color diffuse{0.8f, 0.8f, 0.8f, 1.0f};   // k_d, GL_DIFFUSE; its alpha is the fragment's alpha
  Color specular{0.0f, 0.0f, 0.0f, 1.0f};  // k_s, GL_SPECULAR
  float shininess = 0.0f;                  // n_s >= 0, GL_SHININESS (no upper limit of 128 here)
  std::shared_ptr<const MaterialSpectra> spectra;  // colors given as spectra, or null: only RGB
  // A texture applied with GL_MODULATE (the lit primary color times the
  // texel; a separate specular added after), or null.
  std::shared_ptr<const Texture> texture;
};

// glLight: one light, with GL_LIGHT0's defaults. Position and spot direction are
// in eye space here (the renderer transforms scene lights, as glLight does).
struct Light {
  Vec4 position{0.0f, 0.0f, 1.0f, 0.0f};   // w = 0: directional, (x,y,z) points towards the light
  Color ambient{0.0f, 0.0f, 0.0f, 1.0f};   // I_La,j
  Color diffuse{1.0f, 1.0f, 1.0f, 1.0f};   // I_Ld,j
  Color specular{1.0f, 1.0f, 1.0f, 1.0f};  // I_Ls,j
  Vec3 spot_direction{0.0f, 0.0f, -1.0f};  // S, the spot axis (need not be unit)
  float spot_exponent = 0.0f;              // e >= 0
  float spot_cutoff = 180.0f;              // degrees, [0,90] or 180 (no spotlight)
  float constant_attenuation = 1.0f;       // a_j >= 0
  float linear_attenuation = 0.0f;         // b_j >= 0, per unit of distance
  float quadratic_attenuation = 0.0f;      // c_j >= 0, per unit of distance squared
  bool enabled = true;                     // a disabled light contributes nothing
  std::shared_ptr<const LightSpectra> spectra;  // colors given as spectra, or null: only RGB
};

// glLightModel, with OpenGL's defaults.
struct LightModel {
  Color ambient{0.2f, 0.2f, 0.2f, 1.0f};  // I_La, GL_LIGHT_MODEL_AMBIENT
  bool local_viewer = false;              // V = normalize(-P) instead of (0,0,1)
  bool two_sided = false;                 // back faces lit with the back material and -N
  bool separate_specular = false;         // GL_SEPARATE_SPECULAR_COLOR
  std::shared_ptr<const Spectrum> ambient_spectrum;  // I_La as a spectrum, or null: only RGB
};

// A shaded color split into its terms; they sum to the color before clamping.
struct ShadeTerms {
  Vec3 emission{0.0f};  // k_e
  Vec3 ambient{0.0f};   // k_a I_La + sum_j att_j spot_j k_a I_La,j
  Vec3 diffuse{0.0f};   // sum_j att_j spot_j B_j k_d I_Ld,j (N.L_j)
  Vec3 specular{0.0f};  // sum_j att_j spot_j B_j k_s I_Ls,j f_s
  float alpha = 1.0f;   // k_d's alpha

  Vec3 sum() const noexcept { return emission + ambient + diffuse + specular; }
};

// The two colors OpenGL carries per vertex: with separate specular the specular
// term travels in `secondary`, else `secondary` is zero. Both clamped to [0,1].
struct LitColor {
  Color primary{0.0f, 0.0f, 0.0f, 1.0f};
  Vec3 secondary{0.0f};

  // The fragment's color: primary + secondary, clamped (GL_COLOR_SUM).
  Color combined() const noexcept;
};

// x^y as OpenGL lighting defines it: x^0 = 1 for x >= 0, and 0^y = 0 for y > 0.
float gl_pow(float x, float y) noexcept;

// 1 / (a + b r + c r^2) for a positional light at distance r; 1 for a directional one.
float attenuation(const Light& light, float distance) noexcept;

// The spotlight factor for a unit vector L from the surface towards the light:
// (max(-L.S, 0))^e inside the cone (-L.S >= cos cutoff), 0 outside; 1 with
// cutoff 180 or for a directional light.
float spot_factor(const Light& light, Vec3 to_light) noexcept;

// B (N.L): Lambert's cosine, zero from behind. N and L unit.
float lambert(Vec3 normal, Vec3 to_light) noexcept;

// B (N.H)^n_s with H = normalize(L + V). All unit.
float blinn_phong_specular(Vec3 normal, Vec3 to_light, Vec3 to_viewer, float shininess) noexcept;

// B (R.V)^n_s with R = 2(N.L)N - L. All unit.
float phong_specular(Vec3 normal, Vec3 to_light, Vec3 to_viewer, float shininess) noexcept;

// The unit vector V from an eye-space point towards the viewer.
Vec3 to_viewer(Vec3 position, const LightModel& light_model) noexcept;

// Every term of the equation at an eye-space point with unit normal N.
ShadeTerms shade_terms(IlluminationModel model, const Material& material, std::span<const Light> lights,
                       const LightModel& light_model, Vec3 position, Vec3 normal) noexcept;

// The terms made into OpenGL's clamped color(s).
LitColor lit_color(const ShadeTerms& terms, const LightModel& light_model) noexcept;

// shade_terms then lit_color.
LitColor shade(IlluminationModel model, const Material& material, std::span<const Light> lights,
               const LightModel& light_model, Vec3 position, Vec3 normal) noexcept;

// The BRDF of the diffuse + specular part, as the lecture writes it:
// I = I_L f_r(w_in, w_out), f_r = B [k_d (N.L) + k_s f_s(L, V)], per channel.
// w_in points to the light, w_out to the viewer, N is the unit normal.
Vec3 brdf(IlluminationModel model, const Material& material, Vec3 normal, Vec3 w_in, Vec3 w_out) noexcept;

}  // namespace glint
