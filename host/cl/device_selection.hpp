#pragma once
// Finding OpenCL devices and choosing one. Devices are numbered across all
// platforms in the order the ICD loader reports them (platform by platform).
//
// A device specification is either empty (the default: the first GPU, else
// the first CPU, else the first device of any type), a decimal index into that
// numbering, or a case-insensitive substring of "<platform name> <device name>".
// Nothing here reads the environment: the entry points (tools/, the tests' and
// benchmarks' mains) fill DeviceOptions from --device and PATCHSEG_DEVICE
// (tools/runtime_settings.hpp).

#include <CL/opencl.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace patchseg::cl {

struct DeviceInfo {
  int index = 0;           // position in the numbering above
  int platform_index = 0;  // position of its platform
  std::string platform_name;
  std::string name;
  std::string type;     // "GPU", "CPU", "accelerator" or "other"
  std::string version;  // CL_DEVICE_VERSION
  std::string driver_version;
  std::uint32_t compute_units = 0;
  std::uint64_t global_mem_bytes = 0;
  std::uint64_t local_mem_bytes = 0;
  std::uint64_t max_alloc_bytes = 0;  // CL_DEVICE_MAX_MEM_ALLOC_SIZE
  std::size_t max_work_group_size = 0;
  std::uint32_t native_float_width = 0;  // CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT (8 on AVX2, 16 on AVX-512)
  ::cl::Device device;
};

// Which device to use and what to say when none is found.
struct DeviceOptions {
  // Device specification (see above); leading and trailing blanks ignored.
  // Default "": the first GPU, else the first CPU, else the first device.
  std::string spec;
  // The ICD loader's vendor folder when the user overrode it (the loader
  // reads $OCL_ICD_VENDORS itself); only named in the error when no platform
  // is found. Default "": the loader's own /etc/OpenCL/vendors.
  std::string icd_vendors;
};

// Every device of every platform. Throws DeviceError when no platform exists
// (the message names the vendor folder searched, options.icd_vendors or
// /etc/OpenCL/vendors, and how to install a driver); platforms without
// devices are skipped.
std::vector<DeviceInfo> list_devices(const DeviceOptions& options = {});

// Properties of one device (index and platform fields left at 0 / empty
// except platform_name).
DeviceInfo describe_device(const ::cl::Device& device);

// The device options.spec names (see above). Throws DeviceError when no
// device exists or none matches, listing the devices that were searched.
DeviceInfo select_device(const DeviceOptions& options);

}  // namespace patchseg::cl
