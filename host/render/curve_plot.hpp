#pragma once
// Training curves as a picture: side-by-side panels, each with a light grid
// (ten divisions per axis) and one polyline per series, every panel scaled
// to its own data range (accuracy panels to [0, 1]). The numbers themselves
// are in the CSV log the plot is drawn from.

#include <string>
#include <vector>

#include "host/render/rgb_image.hpp"

namespace patchseg {

struct CurveSeries {
  std::vector<double> values;  // one per epoch; NaN values are skipped
  Rgb color;
};

struct CurvePanel {
  std::vector<CurveSeries> series;
  bool unit_range = false;  // y from 0 to 1 instead of the data's range
};

// Width x height pixels per panel, panels left to right.
RgbImage plot_curves(const std::vector<CurvePanel>& panels, int panel_width = 480, int panel_height = 320);

}  // namespace patchseg
