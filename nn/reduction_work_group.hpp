#pragma once
// Work-group size of the channel reductions (kernels/nn/bias.cl row_sums):
// 64, or the largest power of two the device allows if smaller. Fixed per device, so the summation order, and therefore
// every result, is reproducible run to run.

#include <cstddef>
#include <string>

#include "host/cl/device_context.hpp"

namespace patchseg::nn {

inline constexpr std::size_t kReductionWorkGroup = 64;

inline std::size_t reduction_work_group(const cl::DeviceContext& context) {
  std::size_t size = kReductionWorkGroup;
  while (size > context.info().max_work_group_size) size /= 2;
  return size;
}

// Build options that set REDUCE_WG for this device.
inline std::string reduction_build_options(const cl::DeviceContext& context) {
  return "-DREDUCE_WG=" + std::to_string(reduction_work_group(context));
}

}  // namespace patchseg::nn
