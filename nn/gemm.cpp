#include "nn/gemm.hpp"

#include <clblast.h>

#include <string>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {
namespace {

// Row-major op(X) rows x cols stored with leading dimension ld.
void check_matrix(const char* name, const cl::Buffer<float>& x, Transpose t, std::size_t rows,
                  std::size_t cols, std::size_t ld) {
  const std::size_t stored_rows = t == Transpose::kNo ? rows : cols;
  const std::size_t stored_cols = t == Transpose::kNo ? cols : rows;
  if (ld < stored_cols) {
    throw Error(std::string("gemm: leading dimension of ") + name + " is " + std::to_string(ld) +
                ", smaller than its " + std::to_string(stored_cols) + " columns");
  }
  const std::size_t needed = stored_rows == 0 ? 0 : (stored_rows - 1) * ld + stored_cols;
  if (x.size() < needed) {
    throw Error(std::string("gemm: matrix ") + name + " needs " + std::to_string(needed) +
                " elements, its buffer has " + std::to_string(x.size()));
  }
}

clblast::Transpose to_clblast(Transpose t) {
  return t == Transpose::kNo ? clblast::Transpose::kNo : clblast::Transpose::kYes;
}

}  // namespace

void gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k,
          float alpha, const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b,
          std::size_t ldb, float beta, cl::Buffer<float>& c, std::size_t ldc) {
  if (m == 0 || n == 0) return;
  check_matrix("C", c, Transpose::kNo, m, n, ldc);
  if (k == 0) {
    throw Error("gemm: inner dimension k is 0");
  }
  check_matrix("A", a, trans_a, m, k, lda);
  check_matrix("B", b, trans_b, k, n, ldb);
  cl_command_queue queue = c.context().queue()();
  PATCHSEG_CL_CHECK(clblast::Gemm<float>(clblast::Layout::kRowMajor, to_clblast(trans_a),
                                         to_clblast(trans_b), m, n, k, alpha, a.get(), 0, lda,
                                         b.get(), 0, ldb, beta, c.get(), 0, ldc, &queue));
}

}  // namespace patchseg::nn
