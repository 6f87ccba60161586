#pragma once
// Row-major single-precision GEMM on the device buffers:
//   C = alpha * op(A) * op(B) + beta * C,  op(A) m x k, op(B) k x n, C m x n,
// with leading dimensions in elements (row strides). Arguments are checked
// against the buffer sizes before anything is enqueued.
//
// Two backends: CLBlast on the device's queue (any OpenCL device), or, on a
// CPU device, the host's BLAS (OpenBLAS) on the mapped buffers: a CPU device
// keeps its buffers in host memory, so mapping copies nothing, and OpenBLAS's
// hand-written kernels run this CPU's GEMMs several times faster than
// CLBlast's generated OpenCL (benchmarks/nn/bench_vgg_gemm). The host backend
// shares each call out over omp_get_max_threads() threads of its own and sets
// OpenBLAS to one thread per call for the whole process (gemm.cpp says why).

#include <cstddef>
#include <string>

#include "host/cl/buffer.hpp"

namespace patchseg::nn {

enum class Transpose { kNo, kYes };

enum class GemmBackend {
  kAuto,      // host BLAS on the CPU path, CLBlast on the GPU path (nn/device_path.hpp; the default)
  kClblast,   // CLBlast on every device
  kHostBlas,  // host BLAS on the mapped buffers (CPU devices only)
};

// "auto", "clblast" or "host"; throws patchseg::Error on another name.
GemmBackend parse_gemm_backend(const std::string& name);
const char* gemm_backend_name(GemmBackend backend);  // the inverse
// The process-wide choice: the last set_gemm_backend, else kAuto. The entry
// points set it from PATCHSEG_GEMM (tools/runtime_settings.hpp).
GemmBackend gemm_backend();
void set_gemm_backend(GemmBackend backend);
// The backend gemm() uses on `context` under the current choice (never
// kAuto). Throws patchseg::Error when host BLAS is asked of a non-CPU device.
GemmBackend resolved_gemm_backend(const cl::DeviceContext& context);

void gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k, float alpha,
          const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b, std::size_t ldb, float beta,
          cl::Buffer<float>& c, std::size_t ldc);

// `batch` GEMMs of the same shape on matrices `stride_*` elements apart in
// each buffer: C_i = alpha op(A_i) op(B_i) + beta C_i, X_i at element
// i * stride_x of its buffer (CLBlast's GemmStridedBatched; host BLAS loops).
struct GemmBatch {
  std::size_t count = 1;
  std::size_t stride_a = 0, stride_b = 0, stride_c = 0;
};
void gemm_batched(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k, float alpha,
                  const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b, std::size_t ldb, float beta,
                  cl::Buffer<float>& c, std::size_t ldc, const GemmBatch& batch);

// 2 m n k: the multiply-adds of one GEMM, counted as two operations each.
inline double gemm_flops(std::size_t m, std::size_t n, std::size_t k) {
  return 2.0 * static_cast<double>(m) * static_cast<double>(n) * static_cast<double>(k);
}

}  // namespace patchseg::nn
