#pragma once
// The one way OpenCL and CLBlast calls are checked: PATCHSEG_CL_CHECK(call)
// runs the call and turns any failure into a patchseg::DeviceError whose
// message names the call and the error code by name, e.g.
//   OpenCL call `queue.enqueueNDRangeKernel(...)` (clEnqueueNDRangeKernel) failed:
//   CL_INVALID_WORK_GROUP_SIZE (-54)
// It accepts calls that return a cl_int status, a clblast::StatusCode, any other
// value (returned unchanged) or nothing, and calls of the C++ bindings, which
// throw ::cl::Error (CL_HPP_ENABLE_EXCEPTIONS).

#include <clblast.h>
#include <CL/opencl.hpp>

#include <string>
#include <type_traits>

#include "host/core/error.hpp"

namespace patchseg::cl {

// Name of an OpenCL or CLBlast status code: "CL_OUT_OF_RESOURCES",
// "CLBlast kInvalidDimension"; "unknown error" when not a known code.
std::string cl_error_name(int code);

// Throws DeviceError "OpenCL call `<call>` failed: <NAME> (<code>)" unless
// code is CL_SUCCESS. `detail` (the failing C function, when known) is added.
void check_cl_status(int code, const char* call, const char* detail = nullptr);

namespace detail {

template <typename F>
decltype(auto) checked_call(F&& f, const char* call) {
  using R = decltype(f());
  try {
    if constexpr (std::is_void_v<R>) {
      f();
    } else if constexpr (std::is_same_v<std::decay_t<R>, cl_int>) {
      const cl_int status = f();
      check_cl_status(status, call);
      return status;
    } else if constexpr (std::is_same_v<std::decay_t<R>, clblast::StatusCode>) {
      const clblast::StatusCode status = f();
      check_cl_status(static_cast<int>(status), call);
      return status;
    } else {
      return f();
    }
  } catch (const ::cl::Error& e) {
    check_cl_status(e.err(), call, e.what());
    throw;  // unreachable: e.err() is never CL_SUCCESS
  }
}

}  // namespace detail
}  // namespace patchseg::cl

#define PATCHSEG_CL_CHECK(call) ::patchseg::cl::detail::checked_call([&]() -> decltype(auto) { return (call); }, #call)

namespace patchseg::cl {

// Sets a kernel's arguments 0, 1, ... to `args` in order, each checked.
template <typename... Args>
void set_args(::cl::Kernel& kernel, const Args&... args) {
  cl_uint index = 0;
  (PATCHSEG_CL_CHECK(kernel.setArg(index++, args)), ...);
}

}  // namespace patchseg::cl
