#pragma once
// Which device type's choices the automatic settings make. A CPU device
// takes the CPU path (the host's BLAS for GEMMs, nn/gemm.hpp; the direct
// kernels for the smaller convolutions, nn/layers/conv3x3.hpp) and every
// other device the GPU path (CLBlast, Winograd on every layer). kGpu makes a
// CPU device take the GPU path too, so PoCL's CPU device runs, in CI, the
// kernels and choices a GPU would run.

#include <string>

#include "host/cl/device_selection.hpp"

namespace patchseg::nn {

enum class DevicePath {
  kAuto,  // the device's own type (the default)
  kGpu,   // the GPU path on every device
};

// "auto" or "gpu"; throws patchseg::Error on another name.
DevicePath parse_device_path(const std::string& name);
const char* device_path_name(DevicePath path);  // the inverse
// The process-wide choice: the last set_device_path, else kAuto. The entry
// points set it from --device-path or PATCHSEG_DEVICE_PATH
// (tools/runtime_settings.hpp).
DevicePath device_path();
void set_device_path(DevicePath path);

// Whether the automatic choices take the CPU path on `device` under the
// current choice: a CPU device under kAuto.
bool takes_cpu_path(const cl::DeviceInfo& device);

}  // namespace patchseg::nn
