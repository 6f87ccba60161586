// Training curves of 1, 2 and 40 epochs: every series leaves pixels of its
// colour where its points are, the titles, labels and ticks leave text, and
// the tick helpers give round values.
#include "host/render/curve_plot.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/render/text.hpp"

namespace {

using patchseg::CurvePanel;
using patchseg::Rgb;
using patchseg::RgbImage;

constexpr Rgb kTrainColor{31, 119, 180}, kValidationColor{214, 39, 40};

// Loss falling from 2 towards 0.2, accuracy rising towards 0.9, over `epochs`.
std::vector<CurvePanel> curve_panels(int epochs) {
  std::vector<double> loss, validation_loss, accuracy, validation_accuracy;
  for (int e = 0; e < epochs; ++e) {
    loss.push_back(0.2 + 1.8 * std::exp(-0.15 * e));
    validation_loss.push_back(0.3 + 1.8 * std::exp(-0.12 * e));
    accuracy.push_back(0.9 - 0.7 * std::exp(-0.15 * e));
    validation_accuracy.push_back(0.85 - 0.7 * std::exp(-0.12 * e));
  }
  return {
      {{{loss, kTrainColor, "loss, training"}, {validation_loss, kValidationColor, "loss, validation"}},
       "Loss",
       "epoch",
       "loss",
       false,
       true},
      {{{accuracy, kTrainColor, "accuracy, training"}, {validation_accuracy, kValidationColor, "accuracy, validation"}},
       "Accuracy",
       "epoch",
       "accuracy",
       true,
       false}};
}

// Pixels of `color` in the columns [x0, x1) and rows [y0, y1).
int pixels_of(const RgbImage& image, Rgb color, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += image.at(x, y) == color;
  return n;
}

// Dark pixels (text) in the rows [y0, y1) of the panel at [x0, x1).
int dark_pixels(const RgbImage& image, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Rgb p = image.at(x, y);
      n += p[0] < 110 && p[1] < 110 && p[2] < 110;
    }
  return n;
}

}  // namespace

TEST_CASE("curve plots of 1, 2 and 40 epochs show every series and their text", "[render][curve_plot]") {
  REQUIRE(patchseg::text_available());  // scripts/setup.sh installs fonts-dejavu-core
  const int width = 560, height = 380;
  for (const int epochs : {1, 2, 40}) {
    INFO(epochs << " epochs");
    const RgbImage image = patchseg::plot_curves(curve_panels(epochs), width, height);
    REQUIRE(image.width == 2 * width);
    REQUIRE(image.height == height);
    for (int panel = 0; panel < 2; ++panel) {
      INFO("panel " << panel);
      const int x0 = panel * width, x1 = x0 + width;
      // Both series inside the plot area (below the title band, above the tick labels).
      CHECK(pixels_of(image, kTrainColor, x0 + 60, x1, 30, height - 50) > (epochs == 1 ? 20 : 60));
      CHECK(pixels_of(image, kValidationColor, x0 + 60, x1, 30, height - 50) > (epochs == 1 ? 20 : 60));
      CHECK(dark_pixels(image, x0, x1, 0, 26) > 30);                          // the title
      CHECK(dark_pixels(image, x0, x1, height - 24, height) > 30);            // the x axis label
      CHECK(dark_pixels(image, x0, x0 + 24, 60, height - 60) > 30);           // the y axis label
      CHECK(dark_pixels(image, x0 + 24, x0 + 70, 30, height - 50) > 30);      // y tick values
      CHECK(dark_pixels(image, x0 + 70, x1, height - 48, height - 28) > 10);  // x tick values
    }
    if (epochs == 1) {
      // The lone point of a run of one epoch is at the middle of the x axis.
      const int middle = 72 + (width - 72 - 16) / 2;
      CHECK(pixels_of(image, kTrainColor, middle - 6, middle + 7, 30, height - 50) > 20);
    }
  }
}

TEST_CASE("tick values are round numbers inside the range", "[render][curve_plot]") {
  CHECK(patchseg::linear_ticks(0, 1, 5) == std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1});
  const std::vector<double> epochs = patchseg::linear_ticks(1, 40, 6);
  CHECK(epochs.front() == 5);
  CHECK(epochs[1] == 10);
  CHECK(epochs.back() == 40);
  CHECK(patchseg::log_ticks(1e-3, 20) == std::vector<double>{1e-3, 1e-2, 1e-1, 1, 10});
  // Under three decades: 1, 2 and 5 times the powers.
  CHECK(patchseg::log_ticks(0.15, 3) == std::vector<double>{0.2, 0.5, 1, 2});
  CHECK(patchseg::tick_label(0.25) == "0.25");
  CHECK(patchseg::tick_label(40) == "40");
  CHECK(patchseg::tick_label(1e-5) == "1e-05");
}
