#include <catch2/catch.hpp>

#include <string>

#include "host/cl/embedded_kernels.hpp"
#include "host/cl/program_cache.hpp"
#include "host/core/error.hpp"
#include "tests/support/cl_test_device.hpp"

using namespace patchseg::cl;

TEST_CASE("source_hash is FNV-1a 64", "[cl]") {
  CHECK(source_hash("") == 14695981039346656037ull);
  CHECK(source_hash("a") == 0xaf63dc4c8601ec8cull);
  CHECK(source_hash("kernel a") != source_hash("kernel b"));
}

TEST_CASE("ProgramCache builds once per (device, source, options)", "[cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  auto& cache = ProgramCache::instance();
  const std::string source = "__kernel void cache_probe(__global float* y) { y[get_global_id(0)] = VALUE; }";
  const std::size_t before = cache.builds();
  const ::cl::Program a = cache.get(ctx.context(), ctx.device(), source, "-DVALUE=1.0f", "probe");
  CHECK(cache.builds() == before + 1);
  const ::cl::Program b = cache.get(ctx.context(), ctx.device(), source, "-DVALUE=1.0f", "probe");
  CHECK(cache.builds() == before + 1);
  CHECK(a() == b());
  const ::cl::Program c = cache.get(ctx.context(), ctx.device(), source, "-DVALUE=2.0f", "probe");
  CHECK(cache.builds() == before + 2);
  CHECK(a() != c());
  // The embedded kernel files go through the same cache.
  const ::cl::Program s1 = ctx.program("smoke/smoke_axpy.cl");
  const std::size_t after = cache.builds();
  const ::cl::Program s2 = ctx.program("smoke/smoke_axpy.cl");
  CHECK(cache.builds() == after);
  CHECK(s1() == s2());
}

TEST_CASE("a failing build throws DeviceError with the log and the device name", "[cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  const std::string bad = "__kernel void broken(__global float* y) { y[0] = undeclared_name; }";
  try {
    ProgramCache::instance().get(ctx.context(), ctx.device(), bad, "", "broken.cl");
    FAIL("no exception");
  } catch (const patchseg::DeviceError& e) {
    const std::string what = e.what();
    CHECK(what.find("broken.cl") != std::string::npos);
    CHECK(what.find(ctx.info().name) != std::string::npos);
    CHECK(what.find("CL_BUILD_PROGRAM_FAILURE") != std::string::npos);
    CHECK(what.find("undeclared_name") != std::string::npos);  // from the build log
  }
}

TEST_CASE("default build options are strict", "[cl]") {
  const std::string options = kDefaultBuildOptions;
  CHECK(options.find("fast-relaxed") == std::string::npos);
  CHECK(options.find("unsafe") == std::string::npos);
  CHECK(options.find("mad-enable") == std::string::npos);
}

TEST_CASE("unknown kernel files are reported", "[cl]") {
  CHECK_THROWS_AS(kernel_source("nn/no_such_file.cl"), patchseg::Error);
  CHECK_FALSE(kernel_source("smoke/smoke_axpy.cl").empty());
}
