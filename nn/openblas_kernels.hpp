#pragma once
// Which of OpenBLAS's kernel sets the host GEMMs run.
//
// A DYNAMIC_ARCH OpenBLAS picks its kernels from the CPU's model number when
// it loads; a CPU newer than the library knows gets the SSE3 "Prescott"
// fallback. Debian 12's OpenBLAS 0.3.21 does this on a 5th-generation Xeon
// (family 6, model 207), where the fallback ran the VGG16 GEMMs 2.7 times
// slower than its AVX-512 kernels (docs/METHOD.md, "GEMM backend").

#include <string>

namespace patchseg::nn {

// The kernel set a CPU runs, by its instruction set: "SkylakeX" with
// AVX-512 (F, BW, DQ, VL), "Haswell" with AVX2 and FMA, else empty (OpenBLAS's
// own choice stands).
std::string openblas_kernels_for_cpu();

// Once per process and before the first BLAS call: where OpenBLAS fell back to
// Prescott on a CPU that runs better kernels, and the user did not choose a
// set with OPENBLAS_CORETYPE, switches to openblas_kernels_for_cpu(). Returns
// the kernel set in use (openblas_get_corename()).
std::string select_openblas_kernels();

}  // namespace patchseg::nn
