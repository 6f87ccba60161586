#pragma once
// The OpenCL device every OpenCL test of a test executable runs on: the one
// PATCHSEG_DEVICE names, else the default choice (first GPU, else first CPU;
// the PoCL CPU device on machines without a GPU). Created once per process so
// programs are compiled once (set POCL_CACHE_DIR to keep PoCL's binaries).

#include "host/cl/device_context.hpp"
#include "tests/support/test_settings.hpp"

namespace patchseg::testing {

inline cl::DeviceContext& cl_test_device() {
  static cl::DeviceContext context = cl::DeviceContext::from_options(test_settings().device_options());
  return context;
}

}  // namespace patchseg::testing
