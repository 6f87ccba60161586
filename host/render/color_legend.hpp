#pragma once
// A legend of colours below a picture: a swatch and a name per entry, laid
// out left to right in as many centred rows as the picture's width needs.
// The names need the font of host/render/text.hpp; without it the swatches
// stand alone.

#include <string>
#include <vector>

#include "host/render/rgb_image.hpp"

namespace patchseg {

struct LegendEntry {
  std::string name;
  Rgb color;
};

// `picture` with the legend's rows added below it (as wide as `picture`).
RgbImage with_color_legend(const RgbImage& picture, const std::vector<LegendEntry>& entries, int text_height = 14);

}  // namespace patchseg
