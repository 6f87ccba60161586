#include "host/render/color_legend.hpp"

#include <algorithm>

#include "host/render/text.hpp"

namespace patchseg {

RgbImage with_color_legend(const RgbImage& picture, const std::vector<LegendEntry>& entries, int text_height) {
  const int swatch = text_height, gap = text_height / 2, spacing = text_height + gap;
  const int row_height = text_height * 2;
  // Each entry's width: swatch, gap, name, spacing to the next.
  std::vector<int> widths;
  for (const LegendEntry& e : entries) widths.push_back(swatch + gap + text_width(e.name, text_height) + spacing);
  std::vector<std::vector<std::size_t>> rows(1);
  int used = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (!rows.back().empty() && used + widths[i] > picture.width - 2 * gap) {
      rows.emplace_back();
      used = 0;
    }
    rows.back().push_back(i);
    used += widths[i];
  }
  RgbImage out(picture.width, picture.height + row_height * static_cast<int>(rows.size()) + gap);
  blit(out, picture, 0, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int row_width = 0;
    for (const std::size_t i : rows[r]) row_width += widths[i];
    row_width -= rows[r].empty() ? 0 : spacing;
    int x = std::max(gap, (picture.width - row_width) / 2);
    const int middle = picture.height + row_height * static_cast<int>(r) + row_height / 2;
    for (const std::size_t i : rows[r]) {
      const Rgb edge{90, 90, 90};
      for (int y = middle - swatch / 2; y < middle - swatch / 2 + swatch; ++y)
        for (int dx = 0; dx < swatch; ++dx) {
          const bool border =
              y == middle - swatch / 2 || y == middle - swatch / 2 + swatch - 1 || dx == 0 || dx == swatch - 1;
          out.set(x + dx, y, border ? edge : entries[i].color);
        }
      draw_text(out, entries[i].name, x + swatch + gap, middle, {text_height, {20, 20, 20}, TextAnchor::kLeft, false});
      x += widths[i];
    }
  }
  return out;
}

}  // namespace patchseg
