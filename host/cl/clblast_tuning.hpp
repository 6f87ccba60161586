#pragma once
// Per-device CLBlast tuning: the kernel parameters CLBlast's tuners found for
// one OpenCL device, stored as one JSON file per device and applied at run
// time with clblast::OverrideParameters, so that CLBlast's GEMM (and the copy,
// pad and transpose kernels it runs around the main kernel) use them instead of
// the library's built-in defaults for that device.
//
// Where the store lives (first match wins, see ClblastTuningLocations):
//   <user_dir>/clblast/<file>       a folder the user names ($PATCHSEG_TUNING_DIR)
//   <per_user_dir>/clblast/<file>   the per-user store
//                                   (~/.local/share/patchseg/tuning by default)
// with <file> = clblast_tuning_file_name(device name), e.g.
// "pthread-haswell-AMD_EPYC.json". A store is keyed by the device name and
// driver version it was measured with (both stored in the file); a store
// whose driver version differs is still applied by default (the parameters
// stay valid, only their speed may change), see ClblastTuningOptions.
//
// File format (version 1), every field required unless marked optional:
//   {
//     "format": "patchseg-clblast-tuning", "version": 1,
//     "device": {"name": "<CL_DEVICE_NAME>", "driver_version": "<CL_DRIVER_VERSION>",
//                "platform": "<CL_PLATFORM_NAME>"},
//     "kernels": [
//       {"kernel": "Xgemm",                      CLBlast database name, see kClblastKernels
//        "precision": 32,                        16, 32, 64, 3232 or 6464 (clblast::Precision)
//        "parameters": {"MWG": 64, ...},         every parameter of that kernel, >= 0
//        "shape": {"m": 512, "n": 512, "k": 512},  optional: the GEMM size it was tuned at
//        "time_ms": 2.41,                        optional: the tuner's best time
//        "source": "clblast_tuner_xgemm -m 512 ..."}  optional: how it was found
//     ]
//   }
// Several entries may name the same kernel and precision with different
// shapes: ClblastTuning::prepare_gemm picks the one nearest to each GEMM.

#include <clblast.h>
#include <CL/opencl.hpp>

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace patchseg::cl {

// The CLBlast kernels a store may hold (the names of CLBlast's database and of
// clblast::OverrideParameters): the indirect GEMM kernel, the direct one, the
// four pre-/post-processing kernels of indirect GEMM and the switch point
// between direct and indirect GEMM ("GemmRoutine": XGEMM_MIN_INDIRECT_SIZE).
inline const std::vector<std::string> kClblastKernels = {"Xgemm",     "XgemmDirect",  "Copy",       "Pad",
                                                         "Transpose", "Padtranspose", "GemmRoutine"};

// A GEMM size: C (m x n) = A (m x k) * B (k x n). All zero means "no shape".
struct GemmShape {
  std::size_t m = 0;
  std::size_t n = 0;
  std::size_t k = 0;
  bool empty() const { return m == 0 && n == 0 && k == 0; }
  bool operator==(const GemmShape&) const = default;
};

// One tuned parameter set of one CLBlast kernel.
struct ClblastKernelTuning {
  std::string kernel;  // one of kClblastKernels
  clblast::Precision precision = clblast::Precision::kSingle;
  std::map<std::string, std::size_t> parameters;  // name -> value, as the tuner reports them
  GemmShape shape;                                // size tuned at; empty when not size-bound
  double time_ms = 0.0;                           // the tuner's best time (0 = unknown)
  std::string source;                             // tuner command line (informative)
};

struct ClblastTuningStore {
  std::string device_name;     // CL_DEVICE_NAME of the tuned device
  std::string driver_version;  // its CL_DRIVER_VERSION
  std::string platform_name;   // CL_PLATFORM_NAME (informative)
  std::vector<ClblastKernelTuning> kernels;
};

// Reads a store. Throws InputError(path, problem) when the file cannot be
// read, is not JSON, or any field is missing, of the wrong type or out of
// range; the problem names the offending entry (e.g. "kernels[2].parameters.MWG").
ClblastTuningStore read_clblast_tuning(const std::filesystem::path& path);
// Writes a store (creating its folder); the output reads back equal.
// Throws InputError(path, ...) when the file cannot be written.
void write_clblast_tuning(const ClblastTuningStore& store, const std::filesystem::path& path);

// Adds `entry` to `store`, replacing an entry of the same kernel, precision
// and shape.
void merge_clblast_tuning(ClblastTuningStore& store, const ClblastKernelTuning& entry);

// Merges `entries` into the store at `path` (a new store when `replace` or
// when there is none) for the device named `device_name` with its driver
// and platform, writes it and returns it. Throws InputError(path, ...) when
// the file holds another device's tuning (without `replace`).
ClblastTuningStore update_clblast_tuning(const std::filesystem::path& path, const std::string& device_name,
                                         const std::string& driver_version, const std::string& platform_name,
                                         const std::vector<ClblastKernelTuning>& entries, bool replace);

// "xgemm (precision 32) at 64x64x64, 1.5 ms: KWG=16 MWG=64 ..." (shape and time when known).
std::string describe(const ClblastKernelTuning& entry);

// File name of a device's store: the device name with every character other
// than [A-Za-z0-9._-] replaced by '_' (runs collapsed), plus ".json".
std::string clblast_tuning_file_name(const std::string& device_name);

// The folders that may hold stores, each laid out as <folder>/clblast/<file>.
// Nothing here reads the environment: the entry points fill this from
// PATCHSEG_TUNING_DIR and the user's home (tools/runtime_settings.hpp).
struct ClblastTuningLocations {
  std::filesystem::path user_dir;      // searched first; default empty: none
  std::filesystem::path per_user_dir;  // searched next; default empty: none
};

// Folders searched for stores, in order: user_dir/clblast, per_user_dir/clblast
// (each only when not empty).
std::vector<std::filesystem::path> clblast_tuning_dirs(const ClblastTuningLocations& locations);
// The first existing store file for `device_name` in clblast_tuning_dirs().
std::optional<std::filesystem::path> find_clblast_tuning_file(const std::string& device_name,
                                                              const ClblastTuningLocations& locations);
// Where a new store for `device_name` is written: the first folder of
// clblast_tuning_dirs() plus clblast_tuning_file_name(device_name). Throws
// Error when both locations are empty.
std::filesystem::path default_clblast_tuning_path(const std::string& device_name,
                                                  const ClblastTuningLocations& locations);

struct ClblastTuningOptions {
  // Where stores are searched (default: nowhere, so for_device finds none).
  ClblastTuningLocations locations;
  // Refuse (return no tuning) when the store was measured with another driver
  // version. Default false: the parameters remain correct, only their speed
  // may differ, so they are applied.
  bool require_same_driver = false;
};

// Applies a store to one device through clblast::OverrideParameters. The
// library's own parameters are read (clblast::RetrieveParameters) before the
// first override so that reset() can restore them.
class ClblastTuning {
 public:
  // `file` is the store's path, used in error messages. Throws Error when the
  // store is for another device than `device` (by CL_DEVICE_NAME).
  ClblastTuning(const ::cl::Device& device, ClblastTuningStore store, std::filesystem::path file = {});

  // The tuning found for `device` by find_clblast_tuning_file, or nothing when
  // no store exists (or, with require_same_driver, when its driver differs).
  // Throws InputError when the file found is malformed.
  static std::optional<ClblastTuning> for_device(const ::cl::Device& device, const ClblastTuningOptions& options = {});

  const ClblastTuningStore& store() const { return store_; }
  const std::filesystem::path& file() const { return file_; }
  // True when the store's driver version equals the device's.
  bool driver_matches() const { return driver_matches_; }

  // Overrides every kernel of the store for which it holds exactly one
  // shape-free entry, and for kernels with shaped entries the one tuned at the
  // largest size (m*n*k). Throws DeviceError naming the file and kernel when
  // CLBlast refuses a parameter set (e.g. a missing parameter).
  void apply();
  // Before a GEMM of this size and precision: overrides Xgemm and XgemmDirect
  // with the entry whose tuned shape is nearest to `shape` (distance: sum of
  // |log(size ratio)| over m, n, k; shape-free entries count as a last
  // resort). Only calls CLBlast when the choice changes; compiled programs of
  // each choice stay in CLBlast's cache. Implies apply() on first use.
  void prepare_gemm(const GemmShape& shape, clblast::Precision precision = clblast::Precision::kSingle);
  // Restores the library's parameters for every kernel this object overrode.
  void reset();

 private:
  void override_entry(std::size_t index);
  // Index into store_.kernels of the entry nearest to `shape`, or -1.
  long nearest(const std::string& kernel, clblast::Precision precision, const GemmShape& shape) const;

  ::cl::Device device_;
  ClblastTuningStore store_;
  std::filesystem::path file_;
  bool driver_matches_ = false;
  bool applied_ = false;
  // Currently applied entry per (kernel, precision), and the library's own
  // parameters captured before the first override.
  std::map<std::pair<std::string, int>, std::size_t> active_;
  std::map<std::pair<std::string, int>, std::map<std::string, std::size_t>> library_defaults_;
};

}  // namespace patchseg::cl
