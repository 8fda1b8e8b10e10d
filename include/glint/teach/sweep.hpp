// Parameter sweeps and side-by-side comparisons: many renders of one scene,
// laid out as a labelled contact sheet.
#pragma once

#include "glint/render.hpp"
#include "glint/teach/sheet.hpp"

#include <functional>
#include <span>
#include <string>
#include <vector>

namespace glint {

// One swept key: its JSON path and the values it takes (JSON text or bare
// strings). Keys in `with` take each value at the same time (in lock step).
struct Vary {
  std::string path;
  std::vector<std::string> values;
  std::vector<std::string> with;  // more paths set to the same values
  std::string label;              // the sheet's name for the key(s); empty: their last keys
};

// `[LABEL:]PATH[+PATH...]=v1,v2,...` as a Vary: `lights[0].diffuse+
// lights[0].specular=[1,1,1],[2,2,2]` sets both keys to each value; `I_L:...`
// names them I_L on the sheet. Values are split at commas outside brackets
// and quotes, so colors may be given as [1,0,0],[0,1,0]. Throws InputError.
Vary parse_vary(const std::string& text);

// The name a sheet gives a Vary: its label, else the last key of each path
// joined by '+' (objects[0].material.shininess -> shininess).
std::string vary_label(const Vary& v);

struct SweepCell {
  std::vector<SceneOverride> overrides;  // the fixed overrides, then one value of each Vary
  Image image;
};

struct SweepResult {
  int columns = 1;               // values of the first Vary
  int rows = 1;                  // the product of the others' counts
  std::vector<SweepCell> cells;  // row by row; the last Vary changes fastest down the rows
  Sheet sheet;                   // the cells with row and column labels
};

// Renders the scene in `text` (read from `file`) once for each combination of
// the values, with `fixed` applied first. Every combination is read and
// validated before any is rendered, so a bad value fails fast naming its path;
// meshes are loaded once. Cells render in parallel; `progress(done, total)`
// is called as they finish (from any thread, one call at a time).
SweepResult sweep(const std::string& text, const std::filesystem::path& file, std::span<const Vary> varies,
                  std::span<const SceneOverride> fixed, const RenderOptions& options,
                  const std::function<void(int, int)>& progress = {}, Warnings* warnings = nullptr);

// What a comparison varies.
enum class CompareBy {
  model,    // blinn-phong, phong
  shading,  // flat, gouraud, phong
  color,    // rgb, spectral
};

struct Comparison {
  std::vector<std::string> names;  // the renders, left to right
  std::vector<Image> renders;
  std::vector<Difference> differences;  // each render but the last against the last
  Sheet sheet;                          // renders on top, differences under them
};

// Renders the scene each way and the amplified differences. `amplify` 0
// chooses the largest power of two (up to 64) that keeps the largest
// difference at most 255.
Comparison compare(const Scene& scene, CompareBy by, const RenderOptions& options, int amplify = 0);

}  // namespace glint
