#include <catch2/catch.hpp>

#include <string>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "tests/support/cl_test_device.hpp"

using patchseg::DeviceError;
using patchseg::cl::check_cl_status;
using patchseg::cl::cl_error_name;

TEST_CASE("cl_error_name names OpenCL and CLBlast codes", "[cl]") {
  CHECK(cl_error_name(CL_SUCCESS) == "CL_SUCCESS");
  CHECK(cl_error_name(CL_OUT_OF_RESOURCES) == "CL_OUT_OF_RESOURCES");
  CHECK(cl_error_name(-54) == "CL_INVALID_WORK_GROUP_SIZE");
  CHECK(cl_error_name(-1001) == "CL_PLATFORM_NOT_FOUND_KHR");
  CHECK(cl_error_name(static_cast<int>(clblast::StatusCode::kInvalidDimension)) == "CLBlast kInvalidDimension");
  CHECK(cl_error_name(12345) == "unknown error");
}

TEST_CASE("check_cl_status throws a DeviceError naming the call and the code", "[cl]") {
  CHECK_NOTHROW(check_cl_status(CL_SUCCESS, "clFinish(queue)"));
  try {
    check_cl_status(CL_INVALID_MEM_OBJECT, "clEnqueueReadBuffer(q, b)");
    FAIL("no exception");
  } catch (const DeviceError& e) {
    const std::string what = e.what();
    CHECK(what.find("clEnqueueReadBuffer(q, b)") != std::string::npos);
    CHECK(what.find("CL_INVALID_MEM_OBJECT (-38)") != std::string::npos);
  }
}

TEST_CASE("PATCHSEG_CL_CHECK turns failing binding calls and statuses into DeviceError", "[cl]") {
  auto& ctx = patchseg::testing::cl_test_device();
  const ::cl::Program program = ctx.program("smoke/smoke_axpy.cl");
  try {
    PATCHSEG_CL_CHECK(::cl::Kernel(program, "no_such_kernel"));
    FAIL("no exception");
  } catch (const DeviceError& e) {
    const std::string what = e.what();
    CHECK(what.find("no_such_kernel") != std::string::npos);
    CHECK(what.find("clCreateKernel") != std::string::npos);
    CHECK(what.find("CL_INVALID_KERNEL_NAME") != std::string::npos);
  }
  CHECK_THROWS_AS(PATCHSEG_CL_CHECK(static_cast<cl_int>(CL_INVALID_VALUE)), DeviceError);
  CHECK_THROWS_AS(PATCHSEG_CL_CHECK(clblast::StatusCode::kInvalidDimension), DeviceError);
  CHECK(PATCHSEG_CL_CHECK(static_cast<cl_int>(CL_SUCCESS)) == CL_SUCCESS);
  CHECK(PATCHSEG_CL_CHECK(ctx.device().getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>()) > 0u);
}
