#include "nn/device_path.hpp"

#include "host/core/named_values.hpp"

namespace patchseg::nn {
namespace {

DevicePath& path_choice() {
  static DevicePath choice = DevicePath::kAuto;
  return choice;
}

constexpr NamedValue<DevicePath> kPathNames[] = {{DevicePath::kAuto, "auto"}, {DevicePath::kGpu, "gpu"}};

}  // namespace

DevicePath parse_device_path(const std::string& name) { return value_named(kPathNames, name, "device path"); }

const char* device_path_name(DevicePath path) { return name_of(kPathNames, path); }

DevicePath device_path() { return path_choice(); }

void set_device_path(DevicePath path) { path_choice() = path; }

bool takes_cpu_path(const cl::DeviceInfo& device) { return device_path() == DevicePath::kAuto && device.type == "CPU"; }

}  // namespace patchseg::nn
