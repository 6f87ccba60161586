#pragma once
// Training curves as a picture: side-by-side panels, each with a title,
// labelled axes with tick values, a light grid at the ticks, a legend naming
// each series, and one polyline with a dot per point for each series. The
// x axis counts epochs from 1; y is the data's range (padded), [0, 1] for
// accuracy panels, or logarithmic. Text needs the font of host/render/text.hpp
// (text_available()); without it the panels are drawn without text.

#include <string>
#include <vector>

#include "host/render/rgb_image.hpp"

namespace patchseg {

struct CurveSeries {
  std::vector<double> values;  // one per epoch; NaN values are skipped
  Rgb color;
  std::string name;  // in the legend
};

struct CurvePanel {
  std::vector<CurveSeries> series;
  std::string title, x_label = "epoch", y_label;
  bool unit_range = false;  // y from 0 to 1 instead of the data's range
  bool log_scale = false;   // y logarithmic (used only when every value is positive)
};

// Width x height pixels per panel, panels left to right.
RgbImage plot_curves(const std::vector<CurvePanel>& panels, int panel_width = 560, int panel_height = 380);

// Tick values for an axis from lo to hi (lo < hi): about `target` round
// numbers (1, 2 or 5 times a power of ten apart) inside [lo, hi].
std::vector<double> linear_ticks(double lo, double hi, int target = 5);
// For a logarithmic axis over [lo, hi] (0 < lo < hi): the powers of ten
// inside it, with 2 and 5 times them when fewer than three powers fall inside.
std::vector<double> log_ticks(double lo, double hi);

// A tick value as a short label: "0.25", "1e-03", "40".
std::string tick_label(double value);

}  // namespace patchseg
