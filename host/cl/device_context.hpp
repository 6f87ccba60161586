#pragma once
// One OpenCL device with its context and in-order command queue: what every
// kernel launch, buffer and CLBlast call of the project runs on.
// Buffers, tensors and layers keep a pointer to their DeviceContext, so it
// must outlive them and stay at one address (do not move it once used).

#include <CL/opencl.hpp>

#include <cstddef>
#include <string>

#include "host/cl/device_selection.hpp"

namespace patchseg::cl {

class DeviceContext {
 public:
  explicit DeviceContext(const DeviceInfo& info);
  // The device options.spec names (see device_selection.hpp); an empty spec
  // picks the first GPU, else the first CPU.
  static DeviceContext from_options(const DeviceOptions& options);
  DeviceContext(DeviceContext&&) = default;
  DeviceContext& operator=(DeviceContext&&) = default;
  // Waits for the queue: an error thrown while the driver still compiles or
  // runs enqueued kernels on its own threads must not let the process exit
  // (and tear down the compiler) under them.
  ~DeviceContext();

  const DeviceInfo& info() const { return info_; }
  const ::cl::Device& device() const { return device_; }
  const ::cl::Context& context() const { return context_; }
  ::cl::CommandQueue& queue() { return queue_; }

  // The program of kernel file `file` (a path under kernels/, e.g.
  // "nn/relu.cl"), built with the default options plus `options`, from the
  // process-wide ProgramCache.
  ::cl::Program program(const std::string& file, const std::string& options = "");
  // A new kernel object for `kernel_name` of that program.
  ::cl::Kernel kernel(const std::string& file, const std::string& kernel_name, const std::string& options = "");

  // Enqueues a 1-D launch over `n` work-items: the global size is n rounded up
  // to a multiple of `local` (0 lets the driver choose the work-group size), so
  // kernels guard with `if (i < n)`. Does nothing when n is 0.
  void enqueue_1d(const ::cl::Kernel& kernel, std::size_t n, std::size_t local = 0);
  // Same for 2-D launches (n0 x n1 work-items, local0 x local1 groups or 0).
  void enqueue_2d(const ::cl::Kernel& kernel, std::size_t n0, std::size_t n1, std::size_t local0 = 0,
                  std::size_t local1 = 0);
  // A 3-D launch over exactly n0 x n1 x n2 work-items, the driver choosing
  // the work-group size. Does nothing when any extent is 0.
  void enqueue_3d(const ::cl::Kernel& kernel, std::size_t n0, std::size_t n1, std::size_t n2);
  // Waits for every enqueued command.
  void finish();

 private:
  DeviceInfo info_;
  ::cl::Device device_;
  ::cl::Context context_;
  ::cl::CommandQueue queue_;
};

// Round n up to a multiple of m (m > 0).
inline std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

}  // namespace patchseg::cl
