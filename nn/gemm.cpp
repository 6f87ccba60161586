#include "nn/gemm.hpp"

#include <cblas.h>
#include <clblast.h>

#include <omp.h>

#include <algorithm>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "nn/device_path.hpp"

namespace patchseg::nn {
namespace {

// Row-major op(X) rows x cols stored with leading dimension ld, the last of
// `count` such matrices starting at element (count - 1) * stride.
void check_matrix(const char* name, const cl::Buffer<float>& x, Transpose t, std::size_t rows, std::size_t cols,
                  std::size_t ld, std::size_t count, std::size_t stride) {
  const std::size_t stored_rows = t == Transpose::kNo ? rows : cols;
  const std::size_t stored_cols = t == Transpose::kNo ? cols : rows;
  if (ld < stored_cols) {
    throw Error(std::string("matrix product: leading dimension of ") + name + " is " + std::to_string(ld) +
                ", smaller than its " + std::to_string(stored_cols) + " columns");
  }
  const std::size_t one = stored_rows == 0 ? 0 : (stored_rows - 1) * ld + stored_cols;
  const std::size_t needed = one == 0 ? 0 : (count - 1) * stride + one;
  if (x.size() < needed) {
    throw Error(std::string("matrix product: matrix ") + name + " needs " + std::to_string(needed) +
                " elements, its buffer has " + std::to_string(x.size()));
  }
}

clblast::Transpose to_clblast(Transpose t) {
  return t == Transpose::kNo ? clblast::Transpose::kNo : clblast::Transpose::kYes;
}

CBLAS_TRANSPOSE to_cblas(Transpose t) { return t == Transpose::kNo ? CblasNoTrans : CblasTrans; }

// The process-wide choice (set by the entry points from PATCHSEG_GEMM).
GemmBackend& backend_choice() {
  static GemmBackend choice = GemmBackend::kAuto;
  return choice;
}

// Maps `buffer` for host access (blocking: waits for the queue's earlier
// commands) and unmaps it when destroyed, which the queue orders before any
// later command.
class MappedBuffer {
 public:
  MappedBuffer(const cl::Buffer<float>& buffer, cl_map_flags flags) : buffer_(&buffer) {
    data_ = static_cast<float*>(PATCHSEG_CL_CHECK(
        buffer.context().queue().enqueueMapBuffer(buffer.handle(), CL_TRUE, flags, 0, buffer.bytes())));
  }
  MappedBuffer(const MappedBuffer&) = delete;
  MappedBuffer& operator=(const MappedBuffer&) = delete;
  ~MappedBuffer() {
    // An unmap failure leaves nothing to recover in a destructor; the next
    // checked call on the queue reports the device's state.
    buffer_->context().queue().enqueueUnmapMemObject(buffer_->handle(), data_);
  }
  float* data() const { return data_; }

 private:
  const cl::Buffer<float>* buffer_;
  float* data_ = nullptr;
};

// Runs body(t) for t in [0, tasks) on up to omp_get_max_threads() threads,
// task t on thread t mod T. The helper threads live for one call: pooled
// threads (OpenBLAS's, OpenMP's) spin after each call before they sleep, and
// on a CPU device they then take the cores from the OpenCL kernels that follow.
void run_on_threads(std::size_t tasks, const std::function<void(std::size_t)>& body) {
  const std::size_t threads = std::min(tasks, static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
  const auto share = [&](std::size_t first) {
    for (std::size_t t = first; t < tasks; t += threads) body(t);
  };
  std::vector<std::thread> helpers;
  for (std::size_t r = 1; r < threads; ++r) helpers.emplace_back(share, r);
  share(0);
  for (std::thread& helper : helpers) helper.join();
}

// The host GEMMs run as single-threaded OpenBLAS calls, each on one matrix of
// the batch or a share of its columns, on run_on_threads: OpenBLAS's own
// threads spin for about 2^28 cycles after every call (its
// OPENBLAS_THREAD_TIMEOUT), which made the width-0.25 training step 1.3 times
// slower on two cores.
void host_gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k, float alpha,
               const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b, std::size_t ldb, float beta,
               cl::Buffer<float>& c, std::size_t ldc, const GemmBatch& batch) {
  // The kernel set was chosen by the entry point (select_openblas_kernels).
  static const bool blas_ready = [] {
    openblas_set_num_threads(1);
    return true;
  }();
  (void)blas_ready;
  const MappedBuffer ma(a, CL_MAP_READ);
  // A and B may be the same buffer as each other but never as C.
  const MappedBuffer mb(b, CL_MAP_READ);
  const MappedBuffer mc(c, beta == 0.0f ? CL_MAP_WRITE_INVALIDATE_REGION : CL_MAP_READ | CL_MAP_WRITE);
  // Tasks: every matrix of the batch, its columns cut into `blocks` pieces of
  // a multiple of 16 so every thread has work even for a batch of one.
  const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  const std::size_t blocks = std::min((threads + batch.count - 1) / batch.count, (n + 15) / 16);
  const std::size_t width = ((n + blocks - 1) / blocks + 15) / 16 * 16;
  run_on_threads(batch.count * blocks, [&](std::size_t t) {
    const std::size_t i = t / blocks;
    const std::size_t first = t % blocks * width;
    if (first >= n) return;
    const std::size_t columns = std::min(width, n - first);
    // Column j of op(B) starts at element j (no transpose) or j * ldb (transposed).
    const std::size_t b_offset = trans_b == Transpose::kNo ? first : first * ldb;
    cblas_sgemm(CblasRowMajor, to_cblas(trans_a), to_cblas(trans_b), static_cast<blasint>(m),
                static_cast<blasint>(columns), static_cast<blasint>(k), alpha, ma.data() + i * batch.stride_a,
                static_cast<blasint>(lda), mb.data() + i * batch.stride_b + b_offset, static_cast<blasint>(ldb), beta,
                mc.data() + i * batch.stride_c + first, static_cast<blasint>(ldc));
  });
}

}  // namespace

constexpr NamedValue<GemmBackend> kBackendNames[] = {
    {GemmBackend::kAuto, "auto"}, {GemmBackend::kClblast, "clblast"}, {GemmBackend::kHostBlas, "host"}};

GemmBackend parse_gemm_backend(const std::string& name) { return value_named(kBackendNames, name, "GEMM backend"); }

const char* gemm_backend_name(GemmBackend backend) { return name_of(kBackendNames, backend); }

GemmBackend gemm_backend() { return backend_choice(); }

void set_gemm_backend(GemmBackend backend) { backend_choice() = backend; }

GemmBackend resolved_gemm_backend(const cl::DeviceContext& context) {
  switch (gemm_backend()) {
    case GemmBackend::kClblast:
      return GemmBackend::kClblast;
    case GemmBackend::kHostBlas:
      if (context.info().type != "CPU") {
        throw DeviceError("GEMM backend \"host\" needs a CPU device; device \"" + context.info().name + "\" is a " +
                          context.info().type + " (use clblast or auto)");
      }
      return GemmBackend::kHostBlas;
    case GemmBackend::kAuto:
      break;
  }
  return takes_cpu_path(context.info()) ? GemmBackend::kHostBlas : GemmBackend::kClblast;
}

void gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k, float alpha,
          const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b, std::size_t ldb, float beta,
          cl::Buffer<float>& c, std::size_t ldc) {
  gemm_batched(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, GemmBatch{});
}

void gemm_batched(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k, float alpha,
                  const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b, std::size_t ldb, float beta,
                  cl::Buffer<float>& c, std::size_t ldc, const GemmBatch& batch) {
  if (m == 0 || n == 0 || batch.count == 0) return;
  check_matrix("C", c, Transpose::kNo, m, n, ldc, batch.count, batch.stride_c);
  if (k == 0) {
    throw Error("matrix product: inner dimension k is 0");
  }
  check_matrix("A", a, trans_a, m, k, lda, batch.count, batch.stride_a);
  check_matrix("B", b, trans_b, k, n, ldb, batch.count, batch.stride_b);
  if (resolved_gemm_backend(c.context()) == GemmBackend::kHostBlas) {
    host_gemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, batch);
    return;
  }
  cl_command_queue queue = c.context().queue()();
  if (batch.count == 1) {
    PATCHSEG_CL_CHECK(clblast::Gemm<float>(clblast::Layout::kRowMajor, to_clblast(trans_a), to_clblast(trans_b), m, n,
                                           k, alpha, a.get(), 0, lda, b.get(), 0, ldb, beta, c.get(), 0, ldc, &queue));
    return;
  }
  PATCHSEG_CL_CHECK(clblast::GemmStridedBatched<float>(
      clblast::Layout::kRowMajor, to_clblast(trans_a), to_clblast(trans_b), m, n, k, alpha, a.get(), 0, lda,
      batch.stride_a, b.get(), 0, ldb, batch.stride_b, beta, c.get(), 0, ldc, batch.stride_c, batch.count, &queue));
}

}  // namespace patchseg::nn
