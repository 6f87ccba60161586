#include "host/descriptors/descriptor_normalization.hpp"

#include <catch2/catch.hpp>

#include "host/core/error.hpp"

using namespace patchseg;

TEST_CASE("normalization uses the min and max of the whole block", "[descriptors][normalization]") {
  DescriptorBlock block(3, 2);
  block << 1.0, 5.0,   //
      3.0, -1.0,       //
      2.0, 2.0;
  const VertexData<unsigned char> valid(3, 1);
  const NormalizationRange r = normalization_range(block, valid);
  CHECK(r.low == -1.0);
  CHECK(r.high == 5.0);
  normalize_block(block, valid);
  CHECK(block(0, 0) == Approx(2.0 / 6.0));
  CHECK(block(0, 1) == 1.0);
  CHECK(block(1, 1) == 0.0);
  CHECK(block(2, 0) == Approx(0.5));
}

TEST_CASE("invalid rows are left out of the range and set to zero", "[descriptors][normalization]") {
  DescriptorBlock block(3, 1);
  block << 1.0, 100.0, 3.0;
  VertexData<unsigned char> valid(3, 1);
  valid[1] = 0;
  normalize_block(block, valid);
  CHECK(block(0, 0) == 0.0);
  CHECK(block(1, 0) == 0.0);
  CHECK(block(2, 0) == 1.0);
}

TEST_CASE("percentile clipping caps the tails before min-max", "[descriptors][normalization]") {
  DescriptorBlock block(101, 1);
  for (int i = 0; i <= 100; ++i) block(i, 0) = i;
  block(100, 0) = 1e6;  // an outlier
  const VertexData<unsigned char> valid(101, 1);
  NormalizationOptions options;
  options.clip_fraction = 0.02;
  const NormalizationRange r = normalization_range(block, valid, options);
  CHECK(r.low == 2.0);
  CHECK(r.high == 98.0);
  normalize_block(block, valid, options);
  CHECK(block(0, 0) == 0.0);
  CHECK(block(100, 0) == 1.0);
  CHECK(block(50, 0) == Approx(0.5));
}

TEST_CASE("a constant block becomes zero and non-finite values are reported", "[descriptors][normalization]") {
  DescriptorBlock block = DescriptorBlock::Constant(4, 3, 7.0);
  const VertexData<unsigned char> valid(4, 1);
  normalize_block(block, valid);
  CHECK(block.cwiseAbs().maxCoeff() == 0.0);
  block(2, 1) = std::nan("");
  CHECK_THROWS_WITH(normalize_block(block, valid), Catch::Contains("vertex 2, channel 1"));
  NormalizationOptions bad;
  bad.clip_fraction = 0.5;
  CHECK_THROWS_AS(normalization_range(block, valid, bad), Error);
}
