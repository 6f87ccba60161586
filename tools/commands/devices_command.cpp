// patchseg devices: lists OpenCL platforms and devices and runs the smoke
// kernel on each. Exit code 4 when no device exists or a smoke test fails.

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "host/cl/device_context.hpp"
#include "host/cl/device_selection.hpp"
#include "host/cl/smoke_kernel.hpp"
#include "host/core/error.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/device_option.hpp"

namespace patchseg::tools {
namespace {

std::string mebibytes(std::uint64_t bytes) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MiB";
  return text.str();
}

struct DevicesOptions {
  std::string device;  // only this device (spec), default all
  bool no_smoke = false;
};

void run_devices(const DevicesOptions& options, const RuntimeSettings& settings) {
  const auto devices = cl::list_devices(settings.device_options());
  int selected = -1;
  if (!options.device.empty()) selected = cl::select_device(settings.device_options(options.device)).index;
  const int default_index = cl::select_device(settings.device_options()).index;
  int failures = 0;
  int last_platform = -1;
  for (const auto& d : devices) {
    if (selected >= 0 && d.index != selected) continue;
    if (d.platform_index != last_platform) {
      std::cout << "platform " << d.platform_index << ": " << d.platform_name << "\n";
      last_platform = d.platform_index;
    }
    std::cout << "  device " << d.index << ": " << d.name << (d.index == default_index ? "  [default]" : "") << "\n"
              << "    type:            " << d.type << "\n"
              << "    version:         " << d.version << " (driver " << d.driver_version << ")\n"
              << "    compute units:   " << d.compute_units << "\n"
              << "    global memory:   " << mebibytes(d.global_mem_bytes) << "\n"
              << "    local memory:    " << mebibytes(d.local_mem_bytes) << "\n"
              << "    max allocation:  " << mebibytes(d.max_alloc_bytes) << "\n"
              << "    max work-group:  " << d.max_work_group_size << "\n"
              << "    float vector:    " << d.native_float_width << " lanes (native)\n";
    if (options.no_smoke) continue;
    cl::SmokeResult result;
    try {
      cl::DeviceContext context(d);
      result = cl::run_smoke_kernel(context);
    } catch (const std::exception& e) {
      result.passed = false;
      result.message = e.what();
    }
    std::cout << "    smoke kernel:    " << (result.passed ? "pass" : "FAIL: " + result.message) << "\n";
    if (!result.passed) ++failures;
  }
  if (failures > 0) {
    throw DeviceError("the smoke kernel failed on " + std::to_string(failures) + " device(s)");
  }
}

}  // namespace

void add_devices_command(CLI::App& app, const RuntimeSettings& settings) {
  auto options = std::make_shared<DevicesOptions>();
  CLI::App* command = app.add_subcommand("devices", "List OpenCL platforms and devices and run a smoke kernel on each");
  command->add_option("--device", options->device, "Only this device: index or name substring");
  command->add_flag("--no-smoke", options->no_smoke, "List only, run no kernel");
  command->callback([options, &settings]() { run_devices(*options, settings); });
}

}  // namespace patchseg::tools
