// The render split by the terms of the lighting equation, each exact:
//   I = k_e + k_a I_La + sum_j att_j spot_j [ k_a I_La,j + B_j (k_d I_Ld,j (N.L) + k_s I_Ls,j f_s) ]
//       emission  global    per-light ambient           diffuse             specular
// The equation is linear in each coefficient, so the scene with every other
// coefficient zeroed renders one term alone, through the same pipeline.
#pragma once

#include "glint/render.hpp"

#include <array>
#include <string_view>

namespace glint {

enum class Term {
  emission,        // k_e
  global_ambient,  // k_a I_La
  light_ambient,   // sum_j att_j spot_j k_a I_La,j
  diffuse,         // sum_j att_j spot_j B_j k_d I_Ld,j (N.L_j)
  specular,        // sum_j att_j spot_j B_j k_s I_Ls,j f_s
};
inline constexpr std::array<Term, 5> all_terms{Term::emission, Term::global_ambient, Term::light_ambient,
                                               Term::diffuse, Term::specular};

// "emission", "ambient-global", "ambient-lights", "diffuse", "specular".
std::string_view to_string(Term term) noexcept;

// The scene with only `term` left: the other material colors, the light
// model's ambient or the lights' ambient zeroed (front and back materials),
// and a black background.
Scene scene_of_term(const Scene& scene, Term term);

struct TermRenders {
  std::array<FloatImage, 5> terms;  // unclamped, in all_terms order, zero where nothing is drawn
  FloatImage sum;                   // the terms added, the background where nothing is drawn
  std::array<Image, 5> images;      // each term as OpenGL draws it alone (render of scene_of_term)
  Image render;                     // the scene's ordinary render
};

// Renders every term, their sum and the ordinary render. The sum equals
// render_unclamped of the scene (up to float rounding), so where no color
// clamps, the sum rounded to bytes is the ordinary render.
TermRenders render_terms(const Scene& scene, const RenderOptions& options = {});

}  // namespace glint
