// The terms of a render on one contact sheet: each term's picture labelled
// with its formula, faint ones optionally brightened, and their sum beside
// them, so that a reader sees what each contributes to the image.
#pragma once

#include "glint/teach/sheet.hpp"
#include "glint/terms.hpp"

#include <array>
#include <cstddef>
#include <string_view>

namespace glint {

// The formula of each term, as the lecture writes it ("k_a I_La", ...).
std::string_view term_formula(Term term) noexcept;

// How much to brighten a term's picture on a sheet: the largest power of two,
// up to 64, that keeps `largest` (its largest channel, unclamped) at or below
// 1; 1 where `largest` is 0 or above a half.
int term_boost(float largest) noexcept;

struct TermsSheet {
  Sheet sheet;                                    // the terms in all_terms order, then their sum
  std::array<std::array<float, 3>, 5> largest{};  // each term's largest r, g, b (unclamped)
  std::array<int, 5> boost{1, 1, 1, 1, 1};        // how much each term's picture is brightened
  Image sum;                                      // the sum of the terms, rounded to bytes
  std::size_t clamped = 0;                        // pixels where `sum` differs from the render
};

// The sheet of render_terms' pictures; with `boost`, each term brightened by
// term_boost (the label says by how much), else as drawn.
TermsSheet terms_sheet(const TermRenders& terms, bool boost);

}  // namespace glint
