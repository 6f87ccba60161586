#include "nn/gemm.hpp"

#include <cblas.h>
#include <clblast.h>

#include <string>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "host/core/process_choice.hpp"

namespace patchseg::nn {
namespace {

// Row-major op(X) rows x cols stored with leading dimension ld, the last of
// `count` such matrices starting at element (count - 1) * stride.
void check_matrix(const char* name, const cl::Buffer<float>& x, Transpose t, std::size_t rows,
                  std::size_t cols, std::size_t ld, std::size_t count, std::size_t stride) {
  const std::size_t stored_rows = t == Transpose::kNo ? rows : cols;
  const std::size_t stored_cols = t == Transpose::kNo ? cols : rows;
  if (ld < stored_cols) {
    throw Error(std::string("gemm: leading dimension of ") + name + " is " + std::to_string(ld) +
                ", smaller than its " + std::to_string(stored_cols) + " columns");
  }
  const std::size_t one = stored_rows == 0 ? 0 : (stored_rows - 1) * ld + stored_cols;
  const std::size_t needed = one == 0 ? 0 : (count - 1) * stride + one;
  if (x.size() < needed) {
    throw Error(std::string("gemm: matrix ") + name + " needs " + std::to_string(needed) +
                " elements, its buffer has " + std::to_string(x.size()));
  }
}

clblast::Transpose to_clblast(Transpose t) {
  return t == Transpose::kNo ? clblast::Transpose::kNo : clblast::Transpose::kYes;
}

CBLAS_TRANSPOSE to_cblas(Transpose t) { return t == Transpose::kNo ? CblasNoTrans : CblasTrans; }

ProcessChoice<GemmBackend>& backend_choice() {
  static ProcessChoice<GemmBackend> choice("PATCHSEG_GEMM", GemmBackend::kAuto, parse_gemm_backend);
  return choice;
}

// Maps `buffer` for host access (blocking: waits for the queue's earlier
// commands) and unmaps it when destroyed, which the queue orders before any
// later command.
class MappedBuffer {
 public:
  MappedBuffer(const cl::Buffer<float>& buffer, cl_map_flags flags) : buffer_(&buffer) {
    data_ = static_cast<float*>(PATCHSEG_CL_CHECK(buffer.context().queue().enqueueMapBuffer(
        buffer.handle(), CL_TRUE, flags, 0, buffer.bytes())));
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

void host_gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k,
               float alpha, const cl::Buffer<float>& a, std::size_t lda,
               const cl::Buffer<float>& b, std::size_t ldb, float beta, cl::Buffer<float>& c,
               std::size_t ldc, const GemmBatch& batch) {
  const MappedBuffer ma(a, CL_MAP_READ);
  // A and B may be the same buffer as each other but never as C.
  const MappedBuffer mb(b, CL_MAP_READ);
  const MappedBuffer mc(c, beta == 0.0f ? CL_MAP_WRITE_INVALIDATE_REGION : CL_MAP_READ | CL_MAP_WRITE);
  for (std::size_t i = 0; i < batch.count; ++i) {
    cblas_sgemm(CblasRowMajor, to_cblas(trans_a), to_cblas(trans_b), static_cast<blasint>(m),
                static_cast<blasint>(n), static_cast<blasint>(k), alpha, ma.data() + i * batch.stride_a,
                static_cast<blasint>(lda), mb.data() + i * batch.stride_b, static_cast<blasint>(ldb),
                beta, mc.data() + i * batch.stride_c, static_cast<blasint>(ldc));
  }
}

}  // namespace

GemmBackend parse_gemm_backend(const std::string& name) {
  if (name == "auto") return GemmBackend::kAuto;
  if (name == "clblast") return GemmBackend::kClblast;
  if (name == "host") return GemmBackend::kHostBlas;
  throw Error("unknown GEMM backend \"" + name + "\" (expected auto, clblast or host)");
}

GemmBackend gemm_backend() { return backend_choice().get(); }

void set_gemm_backend(GemmBackend backend) { backend_choice().set(backend); }

GemmBackend resolved_gemm_backend(const cl::DeviceContext& context) {
  const bool cpu = context.info().type == "CPU";
  switch (gemm_backend()) {
    case GemmBackend::kClblast:
      return GemmBackend::kClblast;
    case GemmBackend::kHostBlas:
      if (!cpu) {
        throw Error("GEMM backend \"host\" needs a CPU device; device \"" + context.info().name +
                    "\" is a " + context.info().type + " (use clblast or auto)");
      }
      return GemmBackend::kHostBlas;
    case GemmBackend::kAuto:
      break;
  }
  return cpu ? GemmBackend::kHostBlas : GemmBackend::kClblast;
}

void gemm(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n, std::size_t k,
          float alpha, const cl::Buffer<float>& a, std::size_t lda, const cl::Buffer<float>& b,
          std::size_t ldb, float beta, cl::Buffer<float>& c, std::size_t ldc) {
  gemm_batched(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, GemmBatch{});
}

void gemm_batched(Transpose trans_a, Transpose trans_b, std::size_t m, std::size_t n,
                  std::size_t k, float alpha, const cl::Buffer<float>& a, std::size_t lda,
                  const cl::Buffer<float>& b, std::size_t ldb, float beta, cl::Buffer<float>& c,
                  std::size_t ldc, const GemmBatch& batch) {
  if (m == 0 || n == 0 || batch.count == 0) return;
  check_matrix("C", c, Transpose::kNo, m, n, ldc, batch.count, batch.stride_c);
  if (k == 0) {
    throw Error("gemm: inner dimension k is 0");
  }
  check_matrix("A", a, trans_a, m, k, lda, batch.count, batch.stride_a);
  check_matrix("B", b, trans_b, k, n, ldb, batch.count, batch.stride_b);
  if (resolved_gemm_backend(c.context()) == GemmBackend::kHostBlas) {
    host_gemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, batch);
    return;
  }
  cl_command_queue queue = c.context().queue()();
  if (batch.count == 1) {
    PATCHSEG_CL_CHECK(clblast::Gemm<float>(clblast::Layout::kRowMajor, to_clblast(trans_a),
                                           to_clblast(trans_b), m, n, k, alpha, a.get(), 0, lda,
                                           b.get(), 0, ldb, beta, c.get(), 0, ldc, &queue));
    return;
  }
  PATCHSEG_CL_CHECK(clblast::GemmStridedBatched<float>(
      clblast::Layout::kRowMajor, to_clblast(trans_a), to_clblast(trans_b), m, n, k, alpha, a.get(), 0,
      lda, batch.stride_a, b.get(), 0, ldb, batch.stride_b, beta, c.get(), 0, ldc, batch.stride_c,
      batch.count, &queue));
}

}  // namespace patchseg::nn
