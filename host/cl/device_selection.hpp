#pragma once
// Finding OpenCL devices and choosing one. Devices are numbered across all
// platforms in the order the ICD loader reports them (platform by platform).
//
// A device specification is either empty (the default: the first GPU, else
// the first CPU, else the first device of any type), a decimal index into that
// numbering, or a case-insensitive substring of "<platform name> <device name>".
// Tools take it from --device, falling back to the PATCHSEG_DEVICE environment
// variable (see resolve_device_spec).

#include <CL/opencl.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace patchseg::cl {

// Environment variable read when no --device option is given.
inline constexpr const char* kDeviceEnvironmentVariable = "PATCHSEG_DEVICE";

struct DeviceInfo {
  int index = 0;                    // position in the numbering above
  int platform_index = 0;           // position of its platform
  std::string platform_name;
  std::string name;
  std::string type;                 // "GPU", "CPU", "accelerator" or "other"
  std::string version;              // CL_DEVICE_VERSION
  std::string driver_version;
  std::uint32_t compute_units = 0;
  std::uint64_t global_mem_bytes = 0;
  std::uint64_t local_mem_bytes = 0;
  std::uint64_t max_alloc_bytes = 0;    // CL_DEVICE_MAX_MEM_ALLOC_SIZE
  std::size_t max_work_group_size = 0;
  std::uint32_t native_float_width = 0;  // CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT (8 on AVX2, 16 on AVX-512)
  ::cl::Device device;
};

// Every device of every platform. Throws DeviceError when no platform exists
// (the message says that the ICD loader was searched and how to install one);
// platforms without devices are skipped.
std::vector<DeviceInfo> list_devices();

// Properties of one device (index and platform fields left at 0 / empty
// except platform_name).
DeviceInfo describe_device(const ::cl::Device& device);

// `spec` when it is not empty, else the PATCHSEG_DEVICE environment
// variable, else "".
std::string resolve_device_spec(const std::string& spec);

// The device a specification names (see above). Throws DeviceError when no
// device exists or none matches, listing the devices that were searched.
DeviceInfo select_device(const std::string& spec);

}  // namespace patchseg::cl
