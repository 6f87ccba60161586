#include <catch2/catch.hpp>

#include <limits>

#include "host/render/colormap.hpp"

using namespace patchseg;

TEST_CASE("viridis hits its stops, interpolates between them and clamps", "[render][colormap]") {
  CHECK(viridis(0.0) == Rgb{68, 1, 84});
  CHECK(viridis(0.5) == Rgb{33, 145, 140});
  CHECK(viridis(1.0) == Rgb{253, 231, 37});
  // Halfway between the stops at 0.75 and 1: (94 + 253) / 2 = 173.5 rounds to 174.
  CHECK(viridis(0.875) == Rgb{174, 216, 68});
  CHECK(viridis(-3.0) == viridis(0.0));
  CHECK(viridis(7.0) == viridis(1.0));
  CHECK(viridis(std::numeric_limits<double>::quiet_NaN()) == viridis(0.0));
}
