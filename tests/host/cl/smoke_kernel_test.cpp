#include <catch2/catch.hpp>

#include "host/cl/smoke_kernel.hpp"
#include "tests/support/cl_test_device.hpp"

TEST_CASE("the smoke kernel runs and is exact on the test device", "[cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  INFO("device: " << ctx.info().name);
  for (int n : {1, 63, 64, 65, 1031}) {
    const patchseg::cl::SmokeResult result = patchseg::cl::run_smoke_kernel(ctx, n);
    INFO("n = " << n << ": " << result.message);
    CHECK(result.passed);
    CHECK(result.message == "ok");
  }
}
