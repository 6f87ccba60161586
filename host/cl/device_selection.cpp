#include "host/cl/device_selection.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>  // strtol

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "host/core/trim.hpp"

namespace patchseg::cl {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string type_name(cl_device_type type) {
  if (type & CL_DEVICE_TYPE_GPU) return "GPU";
  if (type & CL_DEVICE_TYPE_CPU) return "CPU";
  if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

std::string describe_searched(const std::vector<DeviceInfo>& devices) {
  std::string text;
  for (const auto& d : devices) {
    text += "\n  " + std::to_string(d.index) + ": " + d.name + " (" + d.type + ", " + d.platform_name + ")";
  }
  return text;
}

}  // namespace

DeviceInfo describe_device(const ::cl::Device& device) {
  DeviceInfo info;
  info.device = device;
  info.name = trim(PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_NAME>()));
  info.type = type_name(PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_TYPE>()));
  info.version = trim(PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_VERSION>()));
  info.driver_version = trim(PATCHSEG_CL_CHECK(device.getInfo<CL_DRIVER_VERSION>()));
  info.compute_units = PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
  info.global_mem_bytes = PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>());
  info.local_mem_bytes = PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_LOCAL_MEM_SIZE>());
  info.max_alloc_bytes = PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>());
  info.max_work_group_size = PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>());
  info.native_float_width = PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT>());
  const ::cl::Platform platform(PATCHSEG_CL_CHECK(device.getInfo<CL_DEVICE_PLATFORM>()));
  info.platform_name = trim(PATCHSEG_CL_CHECK(platform.getInfo<CL_PLATFORM_NAME>()));
  return info;
}

std::vector<DeviceInfo> list_devices(const DeviceOptions& options) {
  std::vector<::cl::Platform> platforms;
  cl_int status = CL_SUCCESS;
  try {
    status = ::cl::Platform::get(&platforms);
  } catch (const ::cl::Error& e) {
    status = e.err();
  }
  if (status != CL_SUCCESS || platforms.empty()) {
    throw DeviceError(
        "no OpenCL platform found: clGetPlatformIDs returned " + cl_error_name(status) +
        " after searching the ICD loader's vendor files (" +
        (options.icd_vendors.empty() ? std::string("/etc/OpenCL/vendors") : "OCL_ICD_VENDORS=" + options.icd_vendors) +
        "); install an OpenCL driver such as pocl-opencl-icd (scripts/setup.sh)");
  }
  std::vector<DeviceInfo> devices;
  for (std::size_t p = 0; p < platforms.size(); ++p) {
    std::vector<::cl::Device> platform_devices;
    try {
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &platform_devices);
    } catch (const ::cl::Error&) {
      continue;  // CL_DEVICE_NOT_FOUND: a platform without devices
    }
    for (const auto& device : platform_devices) {
      DeviceInfo info = describe_device(device);
      info.index = static_cast<int>(devices.size());
      info.platform_index = static_cast<int>(p);
      devices.push_back(std::move(info));
    }
  }
  if (devices.empty()) {
    throw DeviceError("no OpenCL device found on " + std::to_string(platforms.size()) +
                      " platform(s) (clGetDeviceIDs with CL_DEVICE_TYPE_ALL)");
  }
  return devices;
}

DeviceInfo select_device(const DeviceOptions& options) {
  const std::string spec = trim(options.spec);
  const std::vector<DeviceInfo> devices = list_devices(options);
  if (spec.empty()) {
    for (const char* wanted : {"GPU", "CPU"}) {
      for (const auto& d : devices) {
        if (d.type == wanted) return d;
      }
    }
    return devices.front();
  }
  const bool numeric = std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
  if (numeric) {
    const long index = std::strtol(spec.c_str(), nullptr, 10);
    if (index >= 0 && index < static_cast<long>(devices.size())) return devices[index];
    throw DeviceError("OpenCL device index " + spec + " is out of range; searched " + std::to_string(devices.size()) +
                      " device(s):" + describe_searched(devices));
  }
  const std::string needle = lower(spec);
  for (const auto& d : devices) {
    if (lower(d.platform_name + " " + d.name).find(needle) != std::string::npos) return d;
  }
  throw DeviceError("no OpenCL device matches \"" + spec + "\"; searched " + std::to_string(devices.size()) +
                    " device(s):" + describe_searched(devices));
}

}  // namespace patchseg::cl
