#pragma once
// Row-major single-precision GEMM on the device through CLBlast:
//   C = alpha * op(A) * op(B) + beta * C,  op(A) m x k, op(B) k x n, C m x n,
// with leading dimensions in elements (row strides). Arguments are checked
// against the buffer sizes before anything is enqueued.

#include <cstddef>

#include "host/cl/buffer.hpp"

namespace patchseg::nn {

enum class Transpose { kNo, kYes };

void gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k,
          float alpha, const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b,
          std::size_t ldb, float beta, cl::Buffer<float>& c, std::size_t ldc);

// 2 m n k: the multiply-adds of one GEMM, counted as two operations each.
inline double gemm_flops(std::size_t m, std::size_t n, std::size_t k) {
  return 2.0 * static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k);
}

}  // namespace patchseg::nn
