#include "nn/gemm.hpp"

#include <cstdlib>

#include "host/core/error.hpp"
#include "nn/device_path.hpp"
#include "nn/openblas_kernels.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/support/test_settings.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// C = alpha op(A) op(B) + beta C in double, row-major with leading dimensions.
std::vector<double> reference_gemm(bool ta, bool tb, int m, int n, int k, double alpha, const std::vector<float>& a,
                                   int lda, const std::vector<float>& b, int ldb, double beta,
                                   const std::vector<float>& c, int ldc) {
  std::vector<double> out(c.begin(), c.end());
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      double sum = 0.0;
      for (int p = 0; p < k; ++p) {
        const double av = ta ? a[static_cast<std::size_t>(p) * lda + i] : a[static_cast<std::size_t>(i) * lda + p];
        const double bv = tb ? b[static_cast<std::size_t>(j) * ldb + p] : b[static_cast<std::size_t>(p) * ldb + j];
        sum += av * bv;
      }
      const std::size_t at = static_cast<std::size_t>(i) * ldc + j;
      out[at] = alpha * sum + beta * c[at];
    }
  }
  return out;
}

}  // namespace

TEST_CASE("gemm matches a double reference on both backends", "[nn][gemm]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  struct Case {
    int m, n, k, pad;
    float alpha, beta;
  };
  const Case cases[] = {
      {1, 1, 1, 0, 1.0f, 0.0f}, {7, 5, 3, 2, 0.5f, 0.0f}, {33, 17, 65, 0, 1.0f, 0.75f}, {64, 129, 31, 3, -1.0f, 1.0f}};
  std::uint64_t seed = 900;
  for (const Case& t : cases) {
    for (const bool ta : {false, true}) {
      for (const bool tb : {false, true}) {
        const int lda = (ta ? t.m : t.k) + t.pad, ldb = (tb ? t.k : t.n) + t.pad, ldc = t.n + t.pad;
        const int a_rows = ta ? t.k : t.m, b_rows = tb ? t.n : t.k;
        const auto a = random_values(static_cast<std::size_t>(a_rows) * lda, -1.0f, 1.0f, ++seed);
        const auto b = random_values(static_cast<std::size_t>(b_rows) * ldb, -1.0f, 1.0f, ++seed);
        const auto c = random_values(static_cast<std::size_t>(t.m) * ldc, -1.0f, 1.0f, ++seed);
        patchseg::cl::Buffer<float> da(device(), a), db(device(), b), dc(device(), c);
        gemm(ta ? Transpose::kYes : Transpose::kNo, tb ? Transpose::kYes : Transpose::kNo, t.m, t.n, t.k, t.alpha, da,
             lda, db, ldb, t.beta, dc, ldc);
        const auto want = reference_gemm(ta, tb, t.m, t.n, t.k, t.alpha, a, lda, b, ldb, t.beta, c, ldc);
        check_close(std::string(gemm_backend_name(backend)) + " gemm " + std::to_string(t.m) + "x" +
                        std::to_string(t.n) + "x" + std::to_string(t.k) + (ta ? " At" : "") + (tb ? " Bt" : ""),
                    dc.read(), want, Tolerance{1e-5, 1e-5});
      }
    }
  }
}

TEST_CASE("OpenBLAS kernels: only the Prescott fallback is replaced, never the user's choice", "[nn][gemm]") {
  CHECK(openblas_kernels_to_switch_to("Prescott", "", "SkylakeX") == "SkylakeX");
  CHECK(openblas_kernels_to_switch_to("Prescott", "", "Haswell") == "Haswell");
  CHECK(openblas_kernels_to_switch_to("Prescott", "Prescott", "Haswell").empty());
  CHECK(openblas_kernels_to_switch_to("Prescott", "Sandybridge", "Haswell").empty());
  CHECK(openblas_kernels_to_switch_to("Zen", "", "Haswell").empty());
  CHECK(openblas_kernels_to_switch_to("Prescott", "", "").empty());
}

// Also run with OPENBLAS_CORETYPE=Haswell set (tests/nn/CMakeLists.txt).
TEST_CASE("host GEMMs run the user's OpenBLAS kernels, else never the Prescott fallback on a newer CPU", "[nn][gemm]") {
  // The test main selected the kernels with the user's choice; later calls change nothing.
  const std::string asked = patchseg::testing::test_settings().openblas_coretype;
  const std::string kernels = openblas_kernels_in_use();
  CHECK(select_openblas_kernels(asked) == kernels);
  CHECK(select_openblas_kernels("Prescott") == kernels);
  CHECK(openblas_kernels_in_use() == kernels);
  const char* after = std::getenv("OPENBLAS_CORETYPE");
  CHECK((after != nullptr ? after : "") == asked);
  if (!openblas_kernels_for_cpu().empty()) {
    if (asked.empty())
      CHECK(kernels != "Prescott");
    else
      CHECK(kernels == asked);
  }
  // The kernels chosen compute: one host GEMM against the double reference.
  const ScopedGemmBackend scoped(GemmBackend::kHostBlas);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  const int m = 48, n = 80, k = 40;
  const auto a = random_values(static_cast<std::size_t>(m) * k, -1.0f, 1.0f, 31);
  const auto b = random_values(static_cast<std::size_t>(k) * n, -1.0f, 1.0f, 32);
  const std::vector<float> c(static_cast<std::size_t>(m) * n, 0.0f);
  patchseg::cl::Buffer<float> da(device(), a), db(device(), b), dc(device(), c);
  gemm(Transpose::kNo, Transpose::kNo, m, n, k, 1.0f, da, k, db, n, 0.0f, dc, n);
  check_close(kernels + " gemm", dc.read(), reference_gemm(false, false, m, n, k, 1.0, a, k, b, n, 0.0, c, n),
              Tolerance{1e-5, 1e-5});
}

TEST_CASE("gemm backends are chosen by name and per device type", "[nn][gemm]") {
  CHECK(parse_gemm_backend("auto") == GemmBackend::kAuto);
  CHECK(parse_gemm_backend("clblast") == GemmBackend::kClblast);
  CHECK(parse_gemm_backend("host") == GemmBackend::kHostBlas);
  CHECK_THROWS_AS(parse_gemm_backend("cublas"), patchseg::Error);
  for (const GemmBackend b : {GemmBackend::kAuto, GemmBackend::kClblast, GemmBackend::kHostBlas})
    CHECK(parse_gemm_backend(gemm_backend_name(b)) == b);
  const ScopedGemmBackend scoped(GemmBackend::kAuto);
  const GemmBackend resolved = resolved_gemm_backend(device());
  CHECK(resolved == (takes_cpu_path(device().info()) ? GemmBackend::kHostBlas : GemmBackend::kClblast));
  {
    const ScopedChoice<DevicePath, device_path, set_device_path> gpu_path(DevicePath::kGpu);
    CHECK(resolved_gemm_backend(device()) == GemmBackend::kClblast);
  }
  const ScopedChoice<DevicePath, device_path, set_device_path> own_path(DevicePath::kAuto);
  CHECK(resolved_gemm_backend(device()) ==
        (device().info().type == "CPU" ? GemmBackend::kHostBlas : GemmBackend::kClblast));
  CHECK(parse_device_path("gpu") == DevicePath::kGpu);
  CHECK(parse_device_path(device_path_name(DevicePath::kAuto)) == DevicePath::kAuto);
  CHECK_THROWS_WITH(parse_device_path("cpu"), Catch::Contains("unknown device path 'cpu'"));
}

TEST_CASE("gemm rejects buffers smaller than the shapes", "[nn][gemm]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  patchseg::cl::Buffer<float> a(device(), 6), b(device(), 6), c(device(), 3);
  CHECK_THROWS_AS(gemm(Transpose::kNo, Transpose::kNo, 2, 2, 3, 1.0f, a, 3, b, 2, 0.0f, c, 2), patchseg::Error);
}

TEST_CASE("batched gemm equals one gemm per matrix on both backends", "[nn][gemm]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  PATCHSEG_SKIP_UNLESS_RUNS(scoped);
  // Three products C_i (5 x 7) = A_i^T (5 x 4) B_i (4 x 7), matrices padded
  // apart in their buffers (strides larger than the matrices).
  const int m = 5, n = 7, k = 4, count = 3;
  const std::size_t stride_a = k * m + 3, stride_b = k * n + 5, stride_c = m * n + 2;
  const auto a = random_values(count * stride_a, -1.0f, 1.0f, 31);
  const auto b = random_values(count * stride_b, -1.0f, 1.0f, 32);
  const auto c = random_values(count * stride_c, -1.0f, 1.0f, 33);
  patchseg::cl::Buffer<float> da(device(), a), db(device(), b), dc(device(), c);
  gemm_batched(Transpose::kYes, Transpose::kNo, m, n, k, 1.0f, da, m, db, n, 0.5f, dc, n,
               GemmBatch{count, stride_a, stride_b, stride_c});
  const auto got = dc.read();
  for (int i = 0; i < count; ++i) {
    const auto part = [](const std::vector<float>& v, std::size_t from, std::size_t size) {
      return std::vector<float>(v.begin() + static_cast<std::ptrdiff_t>(from),
                                v.begin() + static_cast<std::ptrdiff_t>(from + size));
    };
    const auto want = reference_gemm(true, false, m, n, k, 1.0, part(a, i * stride_a, k * m), m,
                                     part(b, i * stride_b, k * n), n, 0.5, part(c, i * stride_c, m * n), n);
    check_close(std::string(gemm_backend_name(backend)) + " batch " + std::to_string(i), part(got, i * stride_c, m * n),
                want, Tolerance{1e-5, 1e-5});
    // The padding between matrices is left as it was.
    for (std::size_t p = i * stride_c + m * n; p < (i + 1) * stride_c; ++p) CHECK(got[p] == c[p]);
  }
  patchseg::cl::Buffer<float> short_c(device(), 2 * stride_c);
  CHECK_THROWS_AS(gemm_batched(Transpose::kYes, Transpose::kNo, m, n, k, 1.0f, da, m, db, n, 0.0f, short_c, n,
                               GemmBatch{count, stride_a, stride_b, stride_c}),
                  patchseg::Error);
}
