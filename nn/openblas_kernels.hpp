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

// The decision alone: the kernel set to switch to, or "" to keep the loaded
// one. Switches only where OpenBLAS loaded the Prescott fallback (`loaded`),
// the user chose no set (`user_choice`, their OPENBLAS_CORETYPE, "" when
// unset) and the CPU runs a better one (`for_cpu`, openblas_kernels_for_cpu()).
std::string openblas_kernels_to_switch_to(const std::string& loaded, const std::string& user_choice,
                                          const std::string& for_cpu);

// Once per process, by an entry point before the first BLAS call (OpenBLAS
// reads OPENBLAS_CORETYPE itself when it loads, before main; the entry point
// passes the user's value, tools/runtime_settings.hpp): switches to the set
// openblas_kernels_to_switch_to chooses, where this OpenBLAS can switch (a
// DYNAMIC_ARCH build). Later calls change nothing. Returns the kernel set in
// use. The switch sets OPENBLAS_CORETYPE only while OpenBLAS chooses again,
// which is how OpenBLAS takes the choice; the environment stays the user's.
std::string select_openblas_kernels(const std::string& user_choice);

// The kernel set in use (openblas_get_corename()).
std::string openblas_kernels_in_use();

}  // namespace patchseg::nn
