#include "host/render/curve_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace patchseg {

namespace {

constexpr int kMargin = 24;
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kAxis{90, 90, 90};

void draw_panel(RgbImage& image, const CurvePanel& panel, int left, int width, int height) {
  const double x0 = left + kMargin, x1 = left + width - kMargin;
  const double y0 = height - kMargin, y1 = kMargin;  // bottom and top in pixels
  for (int i = 0; i <= 10; ++i) {
    const double fx = x0 + (x1 - x0) * i / 10.0, fy = y0 + (y1 - y0) * i / 10.0;
    draw_line(image, {fx, y0}, {fx, y1}, kGrid);
    draw_line(image, {x0, fy}, {x1, fy}, kGrid);
  }
  draw_line(image, {x0, y0}, {x1, y0}, kAxis);
  draw_line(image, {x0, y0}, {x0, y1}, kAxis);

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::size_t points = 0;
  for (const CurveSeries& s : panel.series) {
    points = std::max(points, s.values.size());
    for (const double v : s.values) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  if (panel.unit_range) lo = 0.0, hi = 1.0;
  if (!(hi > lo)) {  // no data or a flat line: centre it
    const double mid = std::isfinite(lo) ? lo : 0.0;
    lo = mid - 0.5, hi = mid + 0.5;
  }
  const double span_x = points > 1 ? static_cast<double>(points - 1) : 1.0;
  for (const CurveSeries& s : panel.series) {
    bool have_last = false;
    Eigen::Vector2d last;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      if (!std::isfinite(s.values[i])) {
        have_last = false;
        continue;
      }
      const Eigen::Vector2d p(x0 + (x1 - x0) * static_cast<double>(i) / span_x,
                              y0 + (y1 - y0) * (s.values[i] - lo) / (hi - lo));
      if (have_last) draw_line(image, last, p, s.color);
      draw_circle(image, p, 2.0, s.color);
      last = p;
      have_last = true;
    }
  }
}

}  // namespace

RgbImage plot_curves(const std::vector<CurvePanel>& panels, int panel_width, int panel_height) {
  RgbImage image(panel_width * static_cast<int>(std::max<std::size_t>(panels.size(), 1)), panel_height);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    draw_panel(image, panels[p], static_cast<int>(p) * panel_width, panel_width, panel_height);
  }
  return image;
}

}  // namespace patchseg
