#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "host/cl/buffer.hpp"
#include "tests/support/cl_test_device.hpp"

using patchseg::cl::Buffer;

TEST_CASE("Buffer round-trips, fills and copies typed data", "[cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  const std::vector<std::int32_t> values = {3, -1, 4, 1, -5, 9, 2};
  Buffer<std::int32_t> a(ctx, values);
  CHECK(a.size() == values.size());
  CHECK(a.bytes() == values.size() * sizeof(std::int32_t));
  CHECK(a.read() == values);

  std::vector<std::int32_t> middle(3);
  a.read(middle.data(), 3, 2);
  CHECK(middle == std::vector<std::int32_t>{4, 1, -5});
  const std::int32_t patch[2] = {7, 8};
  a.write(patch, 2, 5);
  CHECK(a.read() == std::vector<std::int32_t>{3, -1, 4, 1, -5, 7, 8});

  Buffer<std::int32_t> b(ctx, values.size());
  b.fill(42);
  CHECK(b.read() == std::vector<std::int32_t>(values.size(), 42));
  b.copy_from(a);
  CHECK(b.read() == a.read());
}

TEST_CASE("Buffer checks sizes and ranges", "[cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  Buffer<float> a(ctx, 5);
  CHECK_THROWS_AS(a.write(std::vector<float>(4)), patchseg::Error);
  CHECK_THROWS_AS(a.write(std::vector<float>(6)), patchseg::Error);
  std::vector<float> host(3);
  CHECK_THROWS_AS(a.read(host.data(), 3, 3), patchseg::Error);
  CHECK_THROWS_AS(a.write(host.data(), 1, 5), patchseg::Error);
  CHECK_NOTHROW(a.read(host.data(), 0, 5));
  Buffer<float> b(ctx, 4);
  CHECK_THROWS_AS(b.copy_from(a), patchseg::Error);
  CHECK_THROWS_AS(Buffer<float>(ctx, ctx.info().max_alloc_bytes / sizeof(float) + 1), patchseg::DeviceError);
  Buffer<float> empty(ctx, 0);
  CHECK(empty.empty());
  CHECK(empty.read().empty());
  empty.fill(1.0f);
}
