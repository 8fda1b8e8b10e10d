#include "glint/teach/sheet.hpp"

#include "teach/canvas.hpp"

#include <algorithm>

namespace glint {
namespace {

constexpr unsigned paper = 0xFFFFFF, ink = 0x202020;
constexpr double font_size = 15, title_size = 19;
constexpr int pad = 8;
constexpr int line_h = static_cast<int>(font_size) + 5;

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t nl; (nl = s.find('\n', start)) != std::string::npos; start = nl + 1) out.push_back(s.substr(start, nl - start));
  out.push_back(s.substr(start));
  return out;
}

// The caption's lines: its own lines, each broken at spaces to fit `width`
// (a word wider than that stays whole on a line of its own).
std::vector<std::string> wrapped(cairo_t* cr, const std::string& caption, double width) {
  std::vector<std::string> out;
  for (const std::string& line : lines(caption)) {
    std::string current;
    std::size_t start = 0;
    while (start <= line.size()) {
      const std::size_t space = std::min(line.find(' ', start), line.size());
      const std::string word = line.substr(start, space - start);
      const std::string longer = current.empty() ? word : current + " " + word;
      if (!current.empty() && draw::text_width(cr, longer, font_size) > width) {
        out.push_back(current);
        current = word;
      } else {
        current = longer;
      }
      start = space + 1;
    }
    out.push_back(current);
  }
  return out;
}

}  // namespace

Image captioned(const Image& image, const std::string& caption) {
  if (caption.empty()) return image;
  draw::Surface probe = draw::blank(1, 1, paper);
  draw::Context m = draw::context(probe.get());
  const int width = std::max(image.width, 1);
  const std::vector<std::string> text = wrapped(m.get(), caption, width - 2.0 * pad);
  const int strip = static_cast<int>(text.size()) * line_h + pad;
  draw::Surface surface = draw::blank(width, image.height + strip, paper);
  draw::Context cr = draw::context(surface.get());
  draw::set_color(cr.get(), ink);
  for (std::size_t l = 0; l < text.size(); ++l)
    draw::text(cr.get(), text[l], pad, image.height + pad / 2.0 + line_h * (static_cast<double>(l) + 0.5), font_size);
  cr.reset();
  draw::paint_image(surface.get(), image, 0, 0);
  return draw::to_image(surface.get());
}

Image draw_sheet(const Sheet& sheet, std::vector<SheetRect>* cell_rects) {
  const int columns = std::max(1, sheet.columns);
  const int rows = (static_cast<int>(sheet.cells.size()) + columns - 1) / columns;
  int cw = 1, ch = 1;
  std::size_t label_lines = 0;
  for (const SheetCell& c : sheet.cells) {
    cw = std::max(cw, c.image.width), ch = std::max(ch, c.image.height);
    if (!c.label.empty()) label_lines = std::max(label_lines, lines(c.label).size());
  }
  // Text widths need a context; measure on a 1 x 1 surface first.
  draw::Surface probe = draw::blank(1, 1, paper);
  draw::Context m = draw::context(probe.get());
  // A grid cell is as wide as its widest image or text.
  int cell_w = cw;
  for (const SheetCell& c : sheet.cells)
    for (const std::string& l : lines(c.label))
      cell_w = std::max(cell_w, static_cast<int>(draw::text_width(m.get(), l, font_size)) + pad);
  for (const std::string& l : sheet.column_labels)
    cell_w = std::max(cell_w, static_cast<int>(draw::text_width(m.get(), l, font_size)) + pad);
  double row_label_w = 0;
  for (const std::string& l : sheet.row_labels) row_label_w = std::max(row_label_w, draw::text_width(m.get(), l, font_size));
  const int left = row_label_w > 0 ? static_cast<int>(row_label_w) + 3 * pad : pad;
  const int title_h = sheet.title.empty() ? 0 : static_cast<int>(title_size) + 2 * pad;
  const bool column_labels = std::any_of(sheet.column_labels.begin(), sheet.column_labels.end(),
                                         [](const std::string& s) { return !s.empty(); });
  const int column_h = column_labels ? static_cast<int>(font_size) + 2 * pad : 0;
  const int label_h = label_lines > 0 ? static_cast<int>(label_lines) * line_h + pad : 0;
  const int top = pad + title_h + column_h;
  const int step_x = cell_w + pad, step_y = ch + label_h + pad;
  double title_w = draw::text_width(m.get(), sheet.title, title_size);
  const int width = std::max(left + columns * step_x, static_cast<int>(title_w) + 2 * pad);
  const std::vector<std::string> caption =
      sheet.caption.empty() ? std::vector<std::string>{} : wrapped(m.get(), sheet.caption, width - 2.0 * pad);
  const int caption_h = caption.empty() ? 0 : static_cast<int>(caption.size()) * line_h + pad;
  const int height = top + rows * step_y + caption_h;

  draw::Surface surface = draw::blank(width, height, paper);
  draw::Context cr = draw::context(surface.get());
  draw::set_color(cr.get(), ink);
  if (!sheet.title.empty()) draw::text(cr.get(), sheet.title, pad, pad + title_h / 2.0, title_size);
  for (int c = 0; c < columns && c < static_cast<int>(sheet.column_labels.size()); ++c)
    draw::text(cr.get(), sheet.column_labels[c], left + c * step_x + cell_w / 2.0, pad + title_h + column_h / 2.0,
               font_size, draw::Align::center);
  for (int r = 0; r < rows && r < static_cast<int>(sheet.row_labels.size()); ++r)
    draw::text(cr.get(), sheet.row_labels[r], left - 2 * pad, top + r * step_y + ch / 2.0, font_size,
               draw::Align::right);
  for (std::size_t l = 0; l < caption.size(); ++l)
    draw::text(cr.get(), caption[l], pad, top + rows * step_y + line_h * (static_cast<double>(l) + 0.5), font_size);
  if (cell_rects) cell_rects->clear();
  for (std::size_t k = 0; k < sheet.cells.size(); ++k) {
    const SheetCell& cell = sheet.cells[k];
    const int c = static_cast<int>(k) % columns, r = static_cast<int>(k) / columns;
    const int x = left + c * step_x + (cell_w - cell.image.width) / 2, y = top + r * step_y + (ch - cell.image.height) / 2;
    const std::vector<std::string> text = lines(cell.label);
    for (std::size_t l = 0; l < text.size() && !cell.label.empty(); ++l)
      draw::text(cr.get(), text[l], left + c * step_x + cell_w / 2.0,
                 top + r * step_y + ch + pad / 2.0 + line_h * (static_cast<double>(l) + 0.5), font_size,
                 draw::Align::center);
    if (cell_rects) cell_rects->push_back({x, y, cell.image.width, cell.image.height});
  }
  cr.reset();
  // Images last, straight into the pixels, so nothing drawn resamples them.
  for (std::size_t k = 0; k < sheet.cells.size(); ++k) {
    const int c = static_cast<int>(k) % columns, r = static_cast<int>(k) / columns;
    const Image& image = sheet.cells[k].image;
    draw::paint_image(surface.get(), image, left + c * step_x + (cell_w - image.width) / 2,
                      top + r * step_y + (ch - image.height) / 2);
  }
  return draw::to_image(surface.get());
}

Image crop(const Image& image, const SheetRect& rect) {
  if (rect.x < 0 || rect.y < 0) return {};
  Image out;
  out.width = std::max(0, std::min(rect.width, image.width - rect.x));
  out.height = std::max(0, std::min(rect.height, image.height - rect.y));
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int j = 0; j < out.height; ++j)
    std::copy_n(image.pixel(rect.x, rect.y + j), static_cast<std::size_t>(out.width) * 3, out.pixel(0, j));
  return out;
}

}  // namespace glint
