#include "glint/teach/terms_sheet.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace glint {

std::string_view term_formula(Term term) noexcept {
  // In all_terms order, as the lecture writes them.
  static constexpr std::array<std::string_view, all_terms.size()> formulas{
      "k_e", "k_a I_La", "Σ_j att_j spot_j k_a I_La,j", "Σ_j att_j spot_j B k_d I_Ld,j (N·L)",
      "Σ_j att_j spot_j B k_s I_Ls,j f_s"};
  return formulas[static_cast<std::size_t>(term)];
}

int term_boost(float largest) noexcept {
  int boost = 1;
  while (boost < 64 && largest > 0.0f && largest * static_cast<float>(2 * boost) <= 1.0f) boost *= 2;
  return boost;
}

TermsSheet terms_sheet(const TermRenders& t, bool boost) {
  TermsSheet out;
  out.sheet.columns = 3;
  out.sheet.title = "the lighting equation term by term";
  for (std::size_t k = 0; k < all_terms.size(); ++k) {
    const std::string name(to_string(all_terms[k]));
    const std::string formula(term_formula(all_terms[k]));
    auto& top = out.largest[k];
    for (std::size_t i = 0; i < t.terms[k].rgb.size(); ++i) top[i % 3] = std::max(top[i % 3], t.terms[k].rgb[i]);
    out.boost[k] = boost ? term_boost(std::max({top[0], top[1], top[2]})) : 1;
    if (out.boost[k] == 1) {
      out.sheet.cells.push_back({t.images[k], name + "\n" + formula});
    } else {
      FloatImage brighter = t.terms[k];
      for (float& v : brighter.rgb) v *= static_cast<float>(out.boost[k]);
      out.sheet.cells.push_back({to_bytes(brighter), name + " ×" + std::to_string(out.boost[k]) + "\n" + formula});
    }
  }
  out.sum = to_bytes(t.sum);
  for (std::size_t i = 0; i < out.sum.rgb.size(); i += 3)
    out.clamped += out.sum.rgb[i] != t.render.rgb[i] || out.sum.rgb[i + 1] != t.render.rgb[i + 1] ||
                   out.sum.rgb[i + 2] != t.render.rgb[i + 2];
  out.sheet.cells.push_back({out.sum, "sum\n= the render"});
  return out;
}

}  // namespace glint
