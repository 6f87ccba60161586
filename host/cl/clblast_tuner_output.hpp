#pragma once
// Reading what CLBlast's tuner programs (clblast_tuner_xgemm, _xgemm_direct,
// _copy_fast, _copy_pad, _transpose_fast, _transpose_pad, _routine_xgemm of
// the clblast-utils package) report, to fill a ClblastTuningStore.
//
// A tuner writes clblast_<family>_<precision>.json in its working folder when
// a search space is finished, and prints one table row per configuration
// while it runs. A tuner stopped by a time budget has only the rows of its
// unfinished search space, so both are read: the JSON files for the finished
// spaces, the console log (captured line-buffered) for the rest.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "host/cl/clblast_tuning.hpp"

namespace patchseg::cl {

// The CLBlast kernel a parameter set belongs to, from its parameter names
// (MWG.. -> "Xgemm", WGD.. -> "XgemmDirect", COPY_* -> "Copy", PAD_* -> "Pad",
// TRA_* -> "Transpose", PADTRA_* -> "Padtranspose", XGEMM_MIN_INDIRECT_SIZE ->
// "GemmRoutine"); "" when none matches.
std::string clblast_kernel_of(const std::map<std::string, std::size_t>& parameters);

// The best configuration recorded in one tuner JSON file: its
// "best_parameters" with "best_time", the shape from arg_m/arg_n/arg_k for
// the GEMM kernels, source = "<file name> (<kernel_family>)". The PRECISION
// pseudo-parameter becomes the entry's precision. `device_name` (optional)
// receives the file's "device" field. Throws InputError(path, ...) when the
// file is unreadable or lacks those fields.
ClblastKernelTuning read_clblast_tuner_json(const std::filesystem::path& path, std::string* device_name = nullptr);

// Every configuration of a tuner console log whose output matched the
// reference ("results match"), with its time; the GEMM shape comes from the
// log's option list (-m/-n/-k). Rows cut off mid-line are skipped. Throws
// InputError when the file cannot be read.
std::vector<ClblastKernelTuning> read_clblast_tuner_log(const std::filesystem::path& path);

// One entry per kernel (and GEMM shape) for a folder of tuning jobs as
// tools/tune_clblast.sh writes them (<dir>/<job>/clblast_*.json and
// <dir>/<job>/tuner.log): the fastest configuration of each job over its JSON
// files and log. `device_name` receives the device named in the JSON files
// (empty when none). Throws InputError naming the folder when it holds no
// usable result, or when JSON files name different devices.
std::vector<ClblastKernelTuning> import_clblast_tuner_runs(const std::filesystem::path& dir,
                                                           std::string* device_name = nullptr);

}  // namespace patchseg::cl
