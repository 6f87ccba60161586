#include "tools/runtime_settings.hpp"

#include <cstdlib>
#include <stdexcept>

#include "host/cl/build_diagnostics.hpp"
#include "host/core/bundled_data.hpp"
#include "host/core/error.hpp"
#include "host/core/trim.hpp"
#include "nn/openblas_kernels.hpp"

namespace patchseg::tools {
namespace {

// The value of `name`, "" when unset.
std::string value_of(const EnvironmentLookup& lookup, const std::string& name) { return lookup(name).value_or(""); }

// parse(value of `name`), else `fallback` when unset; a parse error names the variable.
template <typename T, typename Parse>
T choice_of(const EnvironmentLookup& lookup, const std::string& name, T fallback, Parse parse) {
  const std::string value = value_of(lookup, name);
  if (value.empty()) return fallback;
  try {
    return parse(value);
  } catch (const Error& e) {
    throw UsageError("environment variable " + name + "=" + value + ": " + e.what());
  }
}

cl::ClblastTuningLocations tuning_locations(const EnvironmentLookup& lookup) {
  cl::ClblastTuningLocations locations;
  locations.user_dir = value_of(lookup, "PATCHSEG_TUNING_DIR");
  const std::string data_home = value_of(lookup, "XDG_DATA_HOME");
  const std::string home = value_of(lookup, "HOME");
  if (!data_home.empty()) {
    locations.per_user_dir = std::filesystem::path(data_home) / "patchseg" / "tuning";
  } else if (!home.empty()) {
    locations.per_user_dir = std::filesystem::path(home) / ".local" / "share" / "patchseg" / "tuning";
  }
  return locations;
}

std::string build_log_path(const EnvironmentLookup& lookup) {
  const std::string cache_home = value_of(lookup, "XDG_CACHE_HOME");
  const std::string home = value_of(lookup, "HOME");
  const std::filesystem::path cache =
      !cache_home.empty() ? std::filesystem::path(cache_home)
                          : (!home.empty() ? std::filesystem::path(home) / ".cache" : std::filesystem::path());
  return cache.empty() ? std::string() : (cache / "patchseg" / "opencl_build.log").string();
}

// A count or index of the launch: a decimal integer >= minimum.
int launch_number(const std::string& value, int minimum) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(value, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || n < minimum) {
    throw Error("an integer of at least " + std::to_string(minimum) + " is needed");
  }
  return n;
}

MpiLaunch mpi_launch(const EnvironmentLookup& lookup) {
  MpiLaunch launch;
  const auto number = [](int minimum) { return [minimum](const std::string& v) { return launch_number(v, minimum); }; };
  launch.size = choice_of(lookup, "OMPI_COMM_WORLD_SIZE", 1, number(1));
  launch.rank = choice_of(lookup, "OMPI_COMM_WORLD_RANK", 0, number(0));
  launch.local_rank = choice_of(lookup, "OMPI_COMM_WORLD_LOCAL_RANK", 0, number(0));
  if (launch.rank >= launch.size) {
    throw UsageError("environment variable OMPI_COMM_WORLD_RANK=" + std::to_string(launch.rank) +
                     ": not below OMPI_COMM_WORLD_SIZE=" + std::to_string(launch.size));
  }
  return launch;
}

}  // namespace

cl::DeviceOptions RuntimeSettings::device_options(const std::string& option) const {
  cl::DeviceOptions options;
  options.spec = trim(option).empty() ? device : trim(option);
  options.icd_vendors = icd_vendors;
  return options;
}

std::optional<std::string> process_environment(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

RuntimeSettings read_runtime_settings(const EnvironmentLookup& lookup) {
  RuntimeSettings settings;
  settings.device = trim(value_of(lookup, "PATCHSEG_DEVICE"));
  settings.icd_vendors = value_of(lookup, "OCL_ICD_VENDORS");
  settings.tuning = tuning_locations(lookup);
  settings.gemm_backend = choice_of(lookup, "PATCHSEG_GEMM", nn::GemmBackend::kAuto, nn::parse_gemm_backend);
  settings.conv_algorithm = choice_of(lookup, "PATCHSEG_CONV", nn::ConvAlgorithm::kAuto, nn::parse_conv_algorithm);
  settings.device_path = choice_of(lookup, "PATCHSEG_DEVICE_PATH", nn::DevicePath::kAuto, nn::parse_device_path);
  settings.model = value_of(lookup, "PATCHSEG_MODEL");
  settings.openblas_coretype = value_of(lookup, "OPENBLAS_CORETYPE");
  settings.build_log = build_log_path(lookup);
  settings.mpi = mpi_launch(lookup);
  return settings;
}

void set_kernel_choice(RuntimeSettings& settings, const std::string& option, const std::string& value) {
  try {
    if (option == "--gemm") {
      settings.gemm_backend = nn::parse_gemm_backend(value);
    } else if (option == "--conv") {
      settings.conv_algorithm = nn::parse_conv_algorithm(value);
    } else if (option == "--device-path") {
      settings.device_path = nn::parse_device_path(value);
    } else {
      throw Error("no such option");
    }
  } catch (const Error& e) {
    throw UsageError(option + " " + value + ": " + e.what());
  }
}

void apply_kernel_choices(const RuntimeSettings& settings) {
  nn::set_gemm_backend(settings.gemm_backend);
  nn::set_conv_algorithm(settings.conv_algorithm);
  nn::set_device_path(settings.device_path);
}

void apply_runtime_settings(const RuntimeSettings& settings, bool verbose) {
  apply_kernel_choices(settings);
  nn::select_openblas_kernels(settings.openblas_coretype);
  cl::set_build_diagnostics({settings.build_log, verbose});
}

std::string default_model_path(const RuntimeSettings& settings) {
  if (!settings.model.empty()) return settings.model;
  try {
    return find_bundled_data("models/default.psm").string();
  } catch (const InputError& e) {
    throw InputError(e.path(),
                     "bundled model not found (looked for share/patchseg/models/default.psm "
                     "beside the executable's folder); pass --model or set PATCHSEG_MODEL");
  }
}

}  // namespace patchseg::tools
