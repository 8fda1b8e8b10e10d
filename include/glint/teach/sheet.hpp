// Contact sheets: images in a labelled grid, for the teaching tools (terms,
// sweeps, comparisons, the presets). Text is DejaVu Sans through FreeType.
#pragma once

#include "glint/image.hpp"

#include <string>
#include <vector>

namespace glint {

struct SheetCell {
  Image image;
  std::string label;  // written under the cell; may be empty
};

struct Sheet {
  std::string title;                       // above the grid; may be empty
  int columns = 1;                         // cells per row
  std::vector<std::string> column_labels;  // above each column; may be empty
  std::vector<std::string> row_labels;     // left of each row; may be empty
  std::vector<SheetCell> cells;            // row by row; a grid cell is as large as the largest image
  std::string caption;                     // under the grid, wrapped to its width; may be empty
};

// Where a cell's image lies in the sheet, in pixels.
struct SheetRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// Draws the sheet. Each image is copied pixel for pixel (never scaled) to the
// rectangle `cell_rects` receives, so a cell can be read back exactly.
// Throws InputError when the font cannot be loaded.
Image draw_sheet(const Sheet& sheet, std::vector<SheetRect>* cell_rects = nullptr);

// The image with `caption` written under it on a white strip, wrapped at
// word breaks to the image's width; the image's pixels stay as they are, at
// the top left.
Image captioned(const Image& image, const std::string& caption);

// The image inside `rect` of `image`.
Image crop(const Image& image, const SheetRect& rect);

}  // namespace glint
