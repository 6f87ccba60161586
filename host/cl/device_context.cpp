#include "host/cl/device_context.hpp"

#include "host/cl/cl_check.hpp"
#include "host/cl/embedded_kernels.hpp"
#include "host/cl/program_cache.hpp"

namespace patchseg::cl {

DeviceContext::DeviceContext(const DeviceInfo& info)
    : info_(info),
      device_(info.device),
      context_(PATCHSEG_CL_CHECK(::cl::Context(device_))),
      queue_(PATCHSEG_CL_CHECK(::cl::CommandQueue(context_, device_))) {}

DeviceContext::~DeviceContext() {
  if (queue_() == nullptr) return;  // moved from
  try {
    queue_.finish();
  } catch (...) {
    // A failed queue has nothing left to wait for, and a destructor has no one to tell.
  }
}

DeviceContext DeviceContext::from_options(const DeviceOptions& options) {
  return DeviceContext(select_device(options));
}

::cl::Program DeviceContext::program(const std::string& file, const std::string& options) {
  return ProgramCache::instance().get(context_, device_, kernel_source(file), options, file);
}

::cl::Kernel DeviceContext::kernel(const std::string& file, const std::string& kernel_name,
                                   const std::string& options) {
  const ::cl::Program built = program(file, options);
  return PATCHSEG_CL_CHECK(::cl::Kernel(built, kernel_name.c_str()));
}

void DeviceContext::enqueue_1d(const ::cl::Kernel& kernel, std::size_t n, std::size_t local) {
  if (n == 0) return;
  const ::cl::NDRange global(local ? round_up(n, local) : n);
  const ::cl::NDRange group = local ? ::cl::NDRange(local) : ::cl::NullRange;
  PATCHSEG_CL_CHECK(queue_.enqueueNDRangeKernel(kernel, ::cl::NullRange, global, group));
}

void DeviceContext::enqueue_2d(const ::cl::Kernel& kernel, std::size_t n0, std::size_t n1, std::size_t local0,
                               std::size_t local1) {
  if (n0 == 0 || n1 == 0) return;
  const bool fixed = local0 != 0 && local1 != 0;
  const ::cl::NDRange global =
      fixed ? ::cl::NDRange(round_up(n0, local0), round_up(n1, local1)) : ::cl::NDRange(n0, n1);
  const ::cl::NDRange group = fixed ? ::cl::NDRange(local0, local1) : ::cl::NullRange;
  PATCHSEG_CL_CHECK(queue_.enqueueNDRangeKernel(kernel, ::cl::NullRange, global, group));
}

void DeviceContext::enqueue_3d(const ::cl::Kernel& kernel, std::size_t n0, std::size_t n1, std::size_t n2) {
  if (n0 == 0 || n1 == 0 || n2 == 0) return;
  PATCHSEG_CL_CHECK(queue_.enqueueNDRangeKernel(kernel, ::cl::NullRange, ::cl::NDRange(n0, n1, n2), ::cl::NullRange));
}

void DeviceContext::finish() { PATCHSEG_CL_CHECK(queue_.finish()); }

}  // namespace patchseg::cl
