#pragma once
// OpenCL C sources compiled into the binary (see cmake/PatchSegEmbedKernels.cmake).

#include <map>
#include <string>

namespace patchseg::cl {

// Every embedded kernel file, keyed by its path under kernels/ ("smoke/smoke_axpy.cl").
const std::map<std::string, std::string>& embedded_kernels();

// The source of one kernel file: the embedded copy, or with PATCHSEG_KERNELS_FROM_DISK
// the file under the source tree's kernels/ folder. Throws patchseg::Error when unknown.
std::string kernel_source(const std::string& name);

}  // namespace patchseg::cl
