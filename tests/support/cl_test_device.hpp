#pragma once
// The OpenCL device every OpenCL test of a test executable runs on: the one
// PATCHSEG_DEVICE names, else the default choice (first GPU, else first CPU;
// the PoCL CPU device on machines without a GPU). Created once per process so
// programs are compiled once (set POCL_CACHE_DIR to keep PoCL's binaries).
//
// Tests of what runs on CPU devices alone (the host BLAS, nn/gemm.hpp) take
// cl_cpu_test_device(): the test device when it is a CPU, else the first CPU
// device of any platform, else none.

#include <memory>
#include <string>

#include "host/cl/device_context.hpp"
#include "tests/support/test_settings.hpp"

namespace patchseg::testing {

inline cl::DeviceContext& cl_test_device() {
  static cl::DeviceContext context = cl::DeviceContext::from_options(test_settings().device_options());
  return context;
}

// nullptr when no platform has a CPU device.
inline cl::DeviceContext* cl_cpu_test_device() {
  static const std::unique_ptr<cl::DeviceContext> context = []() -> std::unique_ptr<cl::DeviceContext> {
    if (cl_test_device().info().type == "CPU") return nullptr;
    for (const cl::DeviceInfo& device : cl::list_devices(test_settings().device_options()))
      if (device.type == "CPU") return std::make_unique<cl::DeviceContext>(device);
    return nullptr;
  }();
  if (cl_test_device().info().type == "CPU") return &cl_test_device();
  return context.get();
}

// Why a CPU-only test cannot run here (cl_cpu_test_device() is nullptr).
inline std::string no_cpu_device_reason() {
  return "skipped: the test device \"" + cl_test_device().info().name + "\" is a " + cl_test_device().info().type +
         " and no OpenCL platform has a CPU device, which the host BLAS needs (install PoCL: pocl-opencl-icd)";
}

}  // namespace patchseg::testing
