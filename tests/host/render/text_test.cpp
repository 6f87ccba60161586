// Text from the run-time font: it has width, leaves pixels of its colour
// where it is anchored, and turned text is taller than wide.
#include "host/render/text.hpp"

#include <catch2/catch.hpp>

#include "host/render/color_legend.hpp"

namespace {

using patchseg::Rgb;
using patchseg::RgbImage;

// The bounding box of the pixels that are not white: {x0, y0, x1, y1}, x1 and y1 past the end.
std::array<int, 4> inked_box(const RgbImage& image) {
  std::array<int, 4> box{image.width, image.height, 0, 0};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y) != Rgb{255, 255, 255}) {
        box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
        box[2] = std::max(box[2], x + 1), box[3] = std::max(box[3], y + 1);
      }
  return box;
}

}  // namespace

TEST_CASE("text is drawn where it is anchored, across or turned", "[render][text]") {
  REQUIRE(patchseg::text_available());  // scripts/setup.sh installs fonts-dejavu-core
  const int width = patchseg::text_width("upper leg", 14);
  CHECK(width > 40);
  CHECK(patchseg::text_width("upper leg upper leg", 14) > 2 * width - 2);

  RgbImage across(200, 40);
  patchseg::draw_text(across, "upper leg", 100, 20, {14, {0, 0, 0}, patchseg::TextAnchor::kCenter, false});
  const auto a = inked_box(across);
  CHECK(a[2] - a[0] > 40);
  CHECK(a[2] - a[0] > 2 * (a[3] - a[1]));
  CHECK(std::abs((a[0] + a[2]) / 2 - 100) <= 3);  // centred on x
  CHECK(a[1] >= 10);
  CHECK(a[3] <= 30);

  RgbImage turned(40, 200);
  patchseg::draw_text(turned, "upper leg", 20, 100, {14, {0, 0, 0}, patchseg::TextAnchor::kCenter, true});
  const auto t = inked_box(turned);
  CHECK(t[3] - t[1] > 2 * (t[2] - t[0]));
  CHECK(std::abs((t[1] + t[3]) / 2 - 100) <= 3);
}

TEST_CASE("a colour legend adds rows of swatches and names below the picture", "[render][text]") {
  REQUIRE(patchseg::text_available());
  const RgbImage picture(240, 100, {200, 200, 200});
  const std::vector<patchseg::LegendEntry> entries = {
      {"head", {230, 25, 75}}, {"hand", {60, 180, 75}}, {"lower arm", {255, 225, 25}}, {"upper arm", {0, 130, 200}}};
  const RgbImage out = patchseg::with_color_legend(picture, entries, 12);
  CHECK(out.width == picture.width);
  CHECK(out.height > picture.height + 20);
  for (const auto& e : entries) {
    int swatch = 0;
    for (int y = picture.height; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) swatch += out.at(x, y) == e.color;
    CHECK(swatch >= 50);  // a 12 x 12 swatch less its border
  }
  // Names: dark pixels below the picture, besides the swatches' borders.
  int dark = 0;
  for (int y = picture.height; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) dark += out.at(x, y)[0] < 60 && out.at(x, y)[2] < 60;
  CHECK(dark > 100);
}
