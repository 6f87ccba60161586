#include "nn/openblas_kernels.hpp"

#include <cblas.h>

#include <cstdlib>  // setenv, unsetenv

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
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl"))
    return "SkylakeX";
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "Haswell";
  return "";
}

std::string openblas_kernels_to_switch_to(const std::string& loaded, const std::string& user_choice,
                                          const std::string& for_cpu) {
  return loaded == "Prescott" && user_choice.empty() ? for_cpu : std::string();
}

std::string select_openblas_kernels(const std::string& user_choice) {
  static const std::string selected = [&user_choice] {
    const std::string better =
        openblas_kernels_to_switch_to(openblas_get_corename(), user_choice, openblas_kernels_for_cpu());
    if (!better.empty() && gotoblas_dynamic_init != nullptr && gotoblas_dynamic_quit != nullptr) {
      setenv("OPENBLAS_CORETYPE", better.c_str(), 1);
      gotoblas_dynamic_quit();
      gotoblas_dynamic_init();
      unsetenv("OPENBLAS_CORETYPE");
    }
    return openblas_kernels_in_use();
  }();
  return selected;
}

std::string openblas_kernels_in_use() { return openblas_get_corename(); }

}  // namespace patchseg::nn
