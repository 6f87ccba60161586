// patchseg tune: imports the results of CLBlast's tuners (a work folder
// written by tools/tune_clblast.sh) into the device's tuning store, or shows
// the store that applies to a device.
//
//   patchseg tune --from clblast-tuning-20260101/    import, merge into the store
//   patchseg tune --show [--device SPEC]              print the store in use

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "host/cl/clblast_tuner_output.hpp"
#include "host/cl/clblast_tuning.hpp"
#include "host/cl/device_selection.hpp"
#include "host/core/error.hpp"
#include "tools/commands/commands.hpp"
#include "tools/commands/device_option.hpp"

namespace patchseg::tools {
namespace {

struct TuneOptions {
  std::string from;      // work folder of tuner jobs
  std::string device;    // device spec; default: the device named in the tuner files
  std::string output;    // store path; default: default_clblast_tuning_path
  bool replace = false;  // start a new store instead of merging into the existing one
  bool show = false;
};

cl::DeviceInfo device_named(const std::string& name, const RuntimeSettings& settings) {
  for (const auto& d : cl::list_devices(settings.device_options())) {
    if (d.name == name) return d;
  }
  throw DeviceError("the tuner results are for device \"" + name +
                    "\", which is not present; name the device with --device");
}

void run_show(const TuneOptions& options, const RuntimeSettings& settings) {
  const cl::DeviceInfo device = cl::select_device(settings.device_options(options.device));
  const auto file = cl::find_clblast_tuning_file(device.name, settings.tuning);
  if (!file) {
    std::cout << "no CLBlast tuning for \"" << device.name << "\"; searched:\n";
    for (const auto& dir : cl::clblast_tuning_dirs(settings.tuning)) {
      std::cout << "  " << (dir / cl::clblast_tuning_file_name(device.name)).string() << "\n";
    }
    return;
  }
  const auto store = cl::read_clblast_tuning(*file);
  std::cout << file->string() << ": device \"" << store.device_name << "\", driver " << store.driver_version
            << (store.driver_version == device.driver_version ? "" : " (device has " + device.driver_version + ")")
            << "\n";
  for (const auto& e : store.kernels) std::cout << "  " << cl::describe(e) << "\n";
}

void run_import(const TuneOptions& options, const RuntimeSettings& settings) {
  std::string named;
  const auto entries = cl::import_clblast_tuner_runs(options.from, &named);
  cl::DeviceInfo device;
  if (!options.device.empty()) {
    device = cl::select_device(settings.device_options(options.device));
    if (!named.empty() && named != device.name) {
      throw InputError(options.from, "results are for \"" + named + "\", not for the selected \"" + device.name + "\"");
    }
  } else if (!named.empty()) {
    device = device_named(named, settings);
  } else {
    device = cl::select_device(settings.device_options());
    std::cerr << "patchseg tune: no tuner JSON names the device; assuming \"" << device.name << "\"\n";
  }
  const std::string output =
      options.output.empty() ? cl::default_clblast_tuning_path(device.name, settings.tuning).string() : options.output;
  const cl::ClblastTuningStore store = cl::update_clblast_tuning(output, device.name, device.driver_version,
                                                                 device.platform_name, entries, options.replace);
  std::cout << "wrote " << output << " (" << store.kernels.size() << " entries; imported " << entries.size() << " from "
            << options.from << "):\n";
  for (const auto& e : entries) std::cout << "  " << cl::describe(e) << "\n";
}

}  // namespace

void add_tune_command(CLI::App& app, const RuntimeSettings& settings) {
  auto options = std::make_shared<TuneOptions>();
  CLI::App* command =
      app.add_subcommand("tune", "Import CLBlast tuner results (tools/tune_clblast.sh) into the device's tuning store");
  command->add_option("--from", options->from, "work folder of tuner jobs (<job>/clblast_*.json, <job>/tuner.log)");
  add_device_option(*command, options->device);
  command->add_option("--output", options->output,
                      "store to write (default: $PATCHSEG_TUNING_DIR/clblast/<device>.json, "
                      "else ~/.local/share/patchseg/tuning/clblast/<device>.json)");
  command->add_flag("--replace", options->replace, "write a new store instead of merging into the existing one");
  command->add_flag("--show", options->show, "print the tuning store that applies to the device");
  command->callback([options, &settings]() {
    if (options->show) {
      run_show(*options, settings);
    } else if (!options->from.empty()) {
      run_import(*options, settings);
    } else {
      throw CLI::CallForHelp();
    }
  });
}

}  // namespace patchseg::tools
