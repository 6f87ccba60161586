#pragma once
// The environment variables PatchSeg honours, read once by an entry point (the
// patchseg command line, the tests' and the benchmarks' mains) and passed down
// as options: no code under host/, nn/ or pipeline/ reads the environment.
//
//   PATCHSEG_DEVICE      OpenCL device when --device is absent: an index or a
//                        name substring (host/cl/device_selection.hpp)
//   OCL_ICD_VENDORS      read by the ICD loader itself; named in the error when
//                        no OpenCL platform is found
//   PATCHSEG_TUNING_DIR  a folder of CLBlast tuning stores searched first and
//                        written by `patchseg tune` (host/cl/clblast_tuning.hpp)
//   XDG_DATA_HOME, HOME  the per-user tuning store, searched next and written
//                        when PATCHSEG_TUNING_DIR is unset:
//                        $XDG_DATA_HOME/patchseg/tuning, else
//                        $HOME/.local/share/patchseg/tuning
//   XDG_CACHE_HOME, HOME the log of the OpenCL compiler's diagnostics
//                        (host/cl/build_diagnostics.hpp):
//                        $XDG_CACHE_HOME/patchseg/opencl_build.log, else
//                        $HOME/.cache/patchseg/opencl_build.log
//   PATCHSEG_GEMM        GEMM backend: auto (default), clblast, host (nn/gemm.hpp)
//   PATCHSEG_CONV        convolution algorithm: auto (default), im2col, winograd,
//                        winograd2x2, direct (nn/layers/conv3x3.hpp)
//   PATCHSEG_DEVICE_PATH which device type's choices `auto` makes: auto (the
//                        device's own, default) or gpu (nn/device_path.hpp)
//   The last three are also the command-line options --gemm, --conv and
//   --device-path of patchseg, the test programs and the benchmarks, which
//   take precedence (kKernelChoices below).
//   PATCHSEG_MODEL       the model `segment` uses without --model; unset: the
//                        bundled one beside the executable (host/core/bundled_data.hpp)
//   OPENBLAS_CORETYPE    read by OpenBLAS itself; when set, the user's kernel
//                        set is kept (nn/openblas_kernels.hpp)
//   OMPI_COMM_WORLD_SIZE, OMPI_COMM_WORLD_RANK, OMPI_COMM_WORLD_LOCAL_RANK
//                        set by Open MPI's mpirun: the process is one rank of
//                        a run (train: data-parallel, the device by local
//                        rank; preprocess: its shard of the meshes)
// An empty value counts as unset.

#include <functional>
#include <optional>
#include <string>

#include "host/cl/clblast_tuning.hpp"
#include "host/cl/device_selection.hpp"
#include "nn/device_path.hpp"
#include "nn/gemm.hpp"
#include "nn/layers/conv3x3.hpp"

namespace patchseg::tools {

// Where this process stands in an mpirun launch (size 1: not launched so).
struct MpiLaunch {
  int size = 1;
  int rank = 0;
  int local_rank = 0;  // among the ranks on this machine
  bool launched() const { return size > 1; }
};

struct RuntimeSettings {
  std::string device;                                           // PATCHSEG_DEVICE, trimmed; "" = the default choice
  std::string icd_vendors;                                      // OCL_ICD_VENDORS; "" = unset
  cl::ClblastTuningLocations tuning;                            // PATCHSEG_TUNING_DIR, the per-user store
  nn::GemmBackend gemm_backend = nn::GemmBackend::kAuto;        // PATCHSEG_GEMM
  nn::ConvAlgorithm conv_algorithm = nn::ConvAlgorithm::kAuto;  // PATCHSEG_CONV
  nn::DevicePath device_path = nn::DevicePath::kAuto;           // PATCHSEG_DEVICE_PATH
  std::string model;                                            // PATCHSEG_MODEL; "" = the bundled model
  std::string openblas_coretype;                                // OPENBLAS_CORETYPE; "" = unset
  std::string build_log;  // the compiler diagnostics' log; "" = none kept (neither variable set)
  MpiLaunch mpi;          // OMPI_COMM_WORLD_*

  // The device a command uses: `option` (its --device) when not blank, else
  // PATCHSEG_DEVICE.
  cl::DeviceOptions device_options(const std::string& option = "") const;
};

// A variable's value, or nothing when it is unset.
using EnvironmentLookup = std::function<std::optional<std::string>(const std::string& name)>;

// The process environment (std::getenv).
std::optional<std::string> process_environment(const std::string& name);

// Reads every variable above through `lookup`. Throws Error naming the
// variable, its value and the accepted values when PATCHSEG_GEMM or
// PATCHSEG_CONV holds another value, or an OMPI_COMM_WORLD_* value is not a
// rank of the launch.
RuntimeSettings read_runtime_settings(const EnvironmentLookup& lookup = process_environment);

// A kernel choice as a command-line option: its name, the variable it
// replaces, and its help.
struct KernelChoice {
  const char* option;
  const char* variable;
  const char* help;
};
inline constexpr KernelChoice kKernelChoices[] = {
    {"--gemm", "PATCHSEG_GEMM",
     "GEMM backend: auto (host BLAS on the CPU path, CLBlast on the GPU path), clblast, host"},
    {"--conv", "PATCHSEG_CONV", "Convolution algorithm: auto, im2col, winograd, winograd2x2, direct"},
    {"--device-path", "PATCHSEG_DEVICE_PATH",
     "Whose choices auto makes: auto (the device type's own) or gpu (a GPU's on every device: CLBlast, Winograd)"},
};
// Sets the setting of kKernelChoices' `option` to `value`. Throws UsageError
// naming the option, its value and the accepted values.
void set_kernel_choice(RuntimeSettings& settings, const std::string& option, const std::string& value);
// Sets the process-wide GEMM backend, convolution algorithm and device path.
void apply_kernel_choices(const RuntimeSettings& settings);

// The process-wide parts, once at start, before any GEMM: the kernel choices
// (apply_kernel_choices), selects the OpenBLAS kernels
// (nn::select_openblas_kernels with the user's OPENBLAS_CORETYPE) and sends
// the OpenCL compiler's diagnostics to the build log, echoed to stderr when
// `verbose` (cl::set_build_diagnostics).
void apply_runtime_settings(const RuntimeSettings& settings, bool verbose = false);

// The model `segment` uses without --model: PATCHSEG_MODEL when set, else the
// bundled share/patchseg/models/default.psm beside the executable. Throws
// InputError naming the path looked at when the bundled model is missing.
std::string default_model_path(const RuntimeSettings& settings);

}  // namespace patchseg::tools
