#include "nn/openblas_kernels.hpp"

#include <cblas.h>

#include <cstdlib>

// OpenBLAS reads OPENBLAS_CORETYPE only in its load-time constructor; these
// two exported functions of its DYNAMIC_ARCH builds drop the kernel table and
// choose it again. Weak, so a single-target build (without them) links and
// keeps the kernels it was built for.
extern "C" {
void gotoblas_dynamic_init(void) __attribute__((weak));
void gotoblas_dynamic_quit(void) __attribute__((weak));
}

namespace patchseg::nn {

std::string openblas_kernels_for_cpu() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    return "SkylakeX";
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "Haswell";
  return "";
}

std::string select_openblas_kernels() {
  static const std::string selected = [] {
    const std::string loaded = openblas_get_corename();
    const std::string better = openblas_kernels_for_cpu();
    const char* user_choice = std::getenv("OPENBLAS_CORETYPE");
    const bool fell_back = loaded == "Prescott";
    if (fell_back && !better.empty() && (user_choice == nullptr || *user_choice == '\0') &&
        gotoblas_dynamic_init != nullptr && gotoblas_dynamic_quit != nullptr) {
      // Set only while the table is chosen: the environment stays the user's.
      setenv("OPENBLAS_CORETYPE", better.c_str(), 1);
      gotoblas_dynamic_quit();
      gotoblas_dynamic_init();
      unsetenv("OPENBLAS_CORETYPE");
    }
    return std::string(openblas_get_corename());
  }();
  return selected;
}

}  // namespace patchseg::nn
