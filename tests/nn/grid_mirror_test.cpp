// The device mirror of input grids against the host reference
// (mirror_raster_rows), for even and odd resolutions and mixed flags.

#include "nn/grid_mirror.hpp"
#include "host/raster/reference_raster.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("the grid mirror swaps rows r and R - 1 - r of the flagged samples", "[nn][mirror]") {
  GridMirror mirror(device());
  for (const int size : {32, 5}) {
    const Shape shape{4, 3, size, size};
    const std::vector<float> values = random_values(shape.count(), -1, 1, 70 + size);
    const std::vector<std::int32_t> flags = {1, 0, 1, 1};
    Tensor batch = make_tensor(shape, values);
    mirror.mirror(batch, flags);
    std::vector<float> expected = values;
    patchseg::mirror_raster_rows(expected, shape.c, size, flags);
    CHECK(batch.download() == expected);
    // Spot check of the layout: sample 0, channel 2, row 0 is the old last row.
    const std::size_t plane = static_cast<std::size_t>(size) * size;
    for (int col = 0; col < size; ++col) {
      CHECK(expected[2 * plane + col] == values[2 * plane + (size - 1) * size + col]);
      CHECK(expected[shape.sample_size() + col] == values[shape.sample_size() + col]);  // sample 1 kept
    }
    mirror.mirror_all(batch);
    mirror.mirror(batch, {0, 1, 0, 0});
    CHECK(batch.download() == values);  // mirroring is an involution
  }
  Tensor batch = make_tensor({2, 1, 4, 4}, std::vector<float>(32, 0.0f));
  CHECK_THROWS_WITH(mirror.mirror(batch, {1}), Catch::Contains("1 flags for 2 samples"));
  std::vector<float> short_values(10);
  CHECK_THROWS_AS(patchseg::mirror_raster_rows(short_values, 1, 4, {1}), patchseg::Error);
}
