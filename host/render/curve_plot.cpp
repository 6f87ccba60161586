#include "host/render/curve_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "host/render/text.hpp"

namespace patchseg {
namespace {

constexpr Rgb kGrid{228, 228, 228};
constexpr Rgb kAxis{70, 70, 70};
constexpr Rgb kText{20, 20, 20};
constexpr int kTitleHeight = 15, kLabelHeight = 13, kTickHeight = 11;
// The plot area's distance from the panel's edges, in pixels.
constexpr int kLeft = 72, kRight = 16, kTop = 34, kBottom = 52;

bool has_data(const CurveSeries& s) {
  return std::any_of(s.values.begin(), s.values.end(), [](double v) { return std::isfinite(v); });
}

// The y axis: value -> fraction of the plot area's height from the bottom.
struct YAxis {
  double lo = 0, hi = 1;
  bool log = false;
  double fraction(double v) const {
    const double t = log ? std::log10(v) : v;
    return (t - lo) / (hi - lo);
  }
  double value_at(double t) const { return log ? std::pow(10.0, t) : t; }
};

YAxis y_axis_of(const CurvePanel& panel) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const CurveSeries& s : panel.series) {
    for (const double v : s.values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  YAxis axis;
  if (panel.unit_range) return axis;
  if (!std::isfinite(lo)) return axis;  // no data at all
  axis.log = panel.log_scale && lo > 0;
  if (axis.log) lo = std::log10(lo), hi = std::log10(hi);
  const double span = hi - lo;
  // A flat line (one epoch) is centred in a band around it.
  const double pad = span > 0 ? 0.06 * span : (axis.log ? 0.25 : std::max(std::abs(lo) * 0.1, 0.05));
  axis.lo = lo - pad;
  axis.hi = hi + pad;
  return axis;
}

void draw_thick_line(RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, Rgb color) {
  draw_line(image, a, b, color);
  draw_line(image, a + Eigen::Vector2d(0, 1), b + Eigen::Vector2d(0, 1), color);
}

// The legend in a box whose top-right corner (bottom-right when `from_bottom`) is at (right, edge).
void draw_legend(RgbImage& image, const CurvePanel& panel, int right, int edge, bool from_bottom) {
  std::vector<const CurveSeries*> shown;
  for (const CurveSeries& s : panel.series)
    if (has_data(s) && !s.name.empty()) shown.push_back(&s);
  if (shown.empty() || !text_available()) return;
  constexpr int kSwatch = 22, kRow = 17, kPad = 6;
  int widest = 0;
  for (const CurveSeries* s : shown) widest = std::max(widest, text_width(s->name, kTickHeight + 1));
  const int width = kPad + kSwatch + 6 + widest + kPad, height = kPad * 2 + kRow * static_cast<int>(shown.size());
  const int left = right - width, top = from_bottom ? edge - height : edge;
  for (int y = top; y < top + height; ++y)
    for (int x = left; x < right; ++x) image.set(x, y, {255, 255, 255});
  const Rgb border{190, 190, 190};
  draw_line(image, {left, top}, {right - 1, top}, border);
  draw_line(image, {left, top + height - 1}, {right - 1, top + height - 1}, border);
  draw_line(image, {left, top}, {left, top + height - 1}, border);
  draw_line(image, {right - 1, top}, {right - 1, top + height - 1}, border);
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const double y = top + kPad + kRow * (static_cast<double>(i) + 0.5);
    draw_thick_line(image, {left + kPad, y}, {left + kPad + kSwatch, y}, shown[i]->color);
    draw_circle(image, {left + kPad + kSwatch / 2.0, y}, 2.5, shown[i]->color);
    draw_text(image, shown[i]->name, left + kPad + kSwatch + 6, static_cast<int>(y),
              {kTickHeight + 1, kText, TextAnchor::kLeft, false});
  }
}

void draw_panel(RgbImage& image, const CurvePanel& panel, int offset, int width, int height) {
  const double x0 = offset + kLeft, x1 = offset + width - kRight;
  const double y0 = height - kBottom, y1 = kTop;  // bottom and top in pixels
  std::size_t epochs = 0;
  for (const CurveSeries& s : panel.series) epochs = std::max(epochs, s.values.size());
  const double last = static_cast<double>(std::max<std::size_t>(epochs, 1));
  // Epochs 1..last, with half an epoch (or 2% of the run) beside the ends so
  // their points stay inside the frame.
  const double x_pad = std::max(0.02 * (last - 1), last < 10 ? 0.5 : 0.0);
  const double x_lo = 1 - x_pad, x_hi = last + x_pad;
  const auto px = [&](double epoch) { return x0 + (x1 - x0) * (epoch - x_lo) / (x_hi - x_lo); };
  const YAxis axis = y_axis_of(panel);
  const auto py = [&](double value) { return y0 + (y1 - y0) * axis.fraction(value); };

  std::vector<double> x_ticks;
  for (const double t : linear_ticks(1, std::max(last, 1.0 + 1e-9), 6))
    if (std::abs(t - std::round(t)) < 1e-9) x_ticks.push_back(std::round(t));
  if (x_ticks.empty()) x_ticks.push_back(1);
  const std::vector<double> y_ticks =
      axis.log ? log_ticks(axis.value_at(axis.lo), axis.value_at(axis.hi)) : linear_ticks(axis.lo, axis.hi, 5);
  for (const double t : x_ticks) draw_line(image, {px(t), y0}, {px(t), y1}, kGrid);
  for (const double t : y_ticks) draw_line(image, {x0, py(t)}, {x1, py(t)}, kGrid);
  draw_line(image, {x0, y0}, {x1, y0}, kAxis);
  draw_line(image, {x0, y0}, {x0, y1}, kAxis);
  const TextStyle tick{kTickHeight, kText, TextAnchor::kCenter, false};
  for (const double t : x_ticks) {
    draw_line(image, {px(t), y0}, {px(t), y0 + 4}, kAxis);
    draw_text(image, tick_label(t), static_cast<int>(std::lround(px(t))), static_cast<int>(y0) + 14, tick);
  }
  for (const double t : y_ticks) {
    draw_line(image, {x0 - 4, py(t)}, {x0, py(t)}, kAxis);
    draw_text(image, tick_label(t), static_cast<int>(x0) - 7, static_cast<int>(std::lround(py(t))),
              {kTickHeight, kText, TextAnchor::kRight, false});
  }
  draw_text(image, panel.title, offset + width / 2, 16, {kTitleHeight, kText, TextAnchor::kCenter, false});
  draw_text(image, panel.x_label, static_cast<int>((x0 + x1) / 2), height - 14,
            {kLabelHeight, kText, TextAnchor::kCenter, false});
  draw_text(image, panel.y_label, offset + 14, static_cast<int>((y0 + y1) / 2),
            {kLabelHeight, kText, TextAnchor::kCenter, true});

  // One epoch or a few: larger dots, so a lone point is plainly seen.
  const double dot = epochs <= 2 ? 4.0 : epochs <= 20 ? 2.5 : 1.8;
  for (const CurveSeries& s : panel.series) {
    bool have_last = false;
    Eigen::Vector2d previous;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double v = s.values[i];
      if (!std::isfinite(v) || (axis.log && !(v > 0))) {
        have_last = false;
        continue;
      }
      const Eigen::Vector2d p(px(static_cast<double>(i) + 1), py(v));
      if (have_last) draw_thick_line(image, previous, p, s.color);
      draw_circle(image, p, dot, s.color);
      previous = p;
      have_last = true;
    }
  }
  // The legend goes in the right-hand corner the curves end away from.
  double end_height = 0;
  int ends = 0;
  for (const CurveSeries& s : panel.series) {
    const auto last_value = std::find_if(s.values.rbegin(), s.values.rend(), [](double v) { return std::isfinite(v); });
    if (last_value != s.values.rend() && (!axis.log || *last_value > 0))
      end_height += axis.fraction(*last_value), ++ends;
  }
  const bool ends_high = ends > 0 && end_height / ends > 0.5;
  draw_legend(image, panel, static_cast<int>(x1) - 6, static_cast<int>(ends_high ? y0 : y1) + (ends_high ? -6 : 6),
              ends_high);
}

}  // namespace

std::vector<double> linear_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;
  const double step = (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * magnitude;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0) || !(hi > lo)) return ticks;
  const int first = static_cast<int>(std::floor(std::log10(lo))), end = static_cast<int>(std::ceil(std::log10(hi)));
  for (int k = first; k <= end; ++k) {
    const double p = std::pow(10.0, k);
    if (p >= lo * (1 - 1e-12) && p <= hi * (1 + 1e-12)) ticks.push_back(p);
  }
  if (ticks.size() >= 3) return ticks;
  ticks.clear();
  for (int k = first; k <= end; ++k)
    for (const double m : {1.0, 2.0, 5.0}) {
      const double t = m * std::pow(10.0, k);
      if (t >= lo * (1 - 1e-12) && t <= hi * (1 + 1e-12)) ticks.push_back(t);
    }
  // Within a factor of 2 and a half: plain steps read better.
  return ticks.size() >= 2 ? ticks : linear_ticks(lo, hi, 4);
}

std::string tick_label(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

RgbImage plot_curves(const std::vector<CurvePanel>& panels, int panel_width, int panel_height) {
  RgbImage image(panel_width * static_cast<int>(std::max<std::size_t>(panels.size(), 1)), panel_height);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    draw_panel(image, panels[p], static_cast<int>(p) * panel_width, panel_width, panel_height);
  }
  return image;
}

}  // namespace patchseg
