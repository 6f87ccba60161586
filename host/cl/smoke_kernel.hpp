#pragma once
// Runs kernels/smoke/smoke_axpy.cl (y = a x + y) on a device and checks every
// element against the exact answer: proves the device compiles and runs code.

#include <string>

#include "host/cl/device_context.hpp"

namespace patchseg::cl {

struct SmokeResult {
  bool passed = false;
  std::string message;  // "ok" or what went wrong (build log, first wrong element)
};

// `n` elements; the inputs are small integers and halves, so a*x+y is exact in
// float with or without fused multiply-add. Never throws: failures are reported.
SmokeResult run_smoke_kernel(DeviceContext& context, int n = 1031);

}  // namespace patchseg::cl
