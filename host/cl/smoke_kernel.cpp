#include "host/cl/smoke_kernel.hpp"

#include <exception>
#include <vector>

#include "host/cl/buffer.hpp"

namespace patchseg::cl {

SmokeResult run_smoke_kernel(DeviceContext& context, int n) {
  SmokeResult result;
  try {
    const float a = 2.0f;
    std::vector<float> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = static_cast<float>(i % 97) - 48.0f;
      y[i] = 0.5f * static_cast<float>(i % 31);
    }
    Buffer<float> x_device(context, x);
    Buffer<float> y_device(context, y);
    ::cl::Kernel kernel = context.kernel("smoke/smoke_axpy.cl", "smoke_axpy");
    PATCHSEG_CL_CHECK(kernel.setArg(0, a));
    PATCHSEG_CL_CHECK(kernel.setArg(1, x_device.handle()));
    PATCHSEG_CL_CHECK(kernel.setArg(2, y_device.handle()));
    PATCHSEG_CL_CHECK(kernel.setArg(3, n));
    context.enqueue_1d(kernel, static_cast<std::size_t>(n), 64);
    const std::vector<float> out = y_device.read();
    for (int i = 0; i < n; ++i) {
      const float expected = a * x[i] + y[i];
      if (out[i] != expected) {
        result.message =
            "element " + std::to_string(i) + " is " + std::to_string(out[i]) + ", expected " + std::to_string(expected);
        return result;
      }
    }
    result.passed = true;
    result.message = "ok";
  } catch (const std::exception& e) {
    result.message = e.what();
  }
  return result;
}

}  // namespace patchseg::cl
