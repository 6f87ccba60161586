#include "host/descriptors/descriptor_normalization.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "host/core/error.hpp"

using namespace patchseg;

TEST_CASE("normalization uses the min and max of the whole block", "[descriptors][normalization]") {
  DescriptorBlock block(3, 2);
  block << 1.0, 5.0,  //
      3.0, -1.0,      //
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
  CHECK_THROWS_WITH(normalize_block(block, valid), Catch::Contains("vertex 2 (channel 1)"));
  NormalizationOptions bad;
  bad.clip_fraction = 0.5;
  CHECK_THROWS_AS(normalization_range(block, valid, bad), Error);
}

TEST_CASE("robust normalization centres the median at 0.5 and scales by the IQR", "[descriptors][normalization]") {
  // 0 .. 100 with the top value an outlier: median 50, quartiles 25 and 75.
  DescriptorBlock block(101, 1);
  for (int i = 0; i <= 100; ++i) block(i, 0) = i;
  block(100, 0) = 1e6;
  VertexData<unsigned char> valid(101, 1);
  const RobustStatistics stats = robust_statistics(block, valid);
  CHECK(stats.median == 50.0);
  CHECK(stats.interquartile_range == 50.0);
  NormalizationOptions options;
  options.mode = NormalizationMode::robust;
  DescriptorBlock mapped = block;
  normalize_block(mapped, valid, options);
  CHECK(mapped(50, 0) == Approx(0.5));
  CHECK(mapped(75, 0) == Approx(0.5 + 0.5 * std::tanh(0.5)));
  CHECK(mapped(0, 0) == Approx(0.5 - 0.5 * std::tanh(1.0)));
  CHECK(mapped(100, 0) == Approx(1.0));
  // Invariant to x -> a x + b with a > 0 (units and offsets of a descriptor).
  DescriptorBlock affine = (block.array() * 3.5 - 20.0).matrix();
  normalize_block(affine, valid, options);
  CHECK((affine - mapped).cwiseAbs().maxCoeff() < 1e-12);
  // Invalid rows neither count nor keep a value.
  valid[100] = 0;
  CHECK(robust_statistics(block, valid).median == 49.0);
  normalize_block(block, valid, options);
  CHECK(block(100, 0) == 0.0);
}

TEST_CASE("robust normalization of a block that is mostly one value falls back to the full range",
          "[descriptors][normalization]") {
  DescriptorBlock block = DescriptorBlock::Constant(5, 1, 2.0);
  block(4, 0) = 6.0;  // IQR 0, range 4
  const VertexData<unsigned char> valid(5, 1);
  NormalizationOptions options;
  options.mode = NormalizationMode::robust;
  normalize_block(block, valid, options);
  CHECK(block(0, 0) == Approx(0.5));
  CHECK(block(4, 0) == Approx(0.5 + 0.5 * std::tanh(1.0)));
  DescriptorBlock constant = DescriptorBlock::Constant(3, 2, 7.0);
  normalize_block(constant, VertexData<unsigned char>(3, 1), options);
  CHECK(constant.cwiseAbs().maxCoeff() == 0.0);
  CHECK(parse_normalization_mode("robust") == NormalizationMode::robust);
  CHECK_THROWS_WITH(parse_normalization_mode("zscore"), Catch::Contains("minmax or robust"));
}
