#pragma once
// Helpers of the network tests: seeded random data, comparison of device
// results with references under an op's tolerance (printing the op and shape
// on failure), and central finite differences in double.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "nn/gemm.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/tensor.hpp"
#include "tests/support/cl_test_device.hpp"
#include "tests/support/op_description.hpp"

namespace patchseg::nn::testing {

// The device a ScopedGemmBackend of the host BLAS moved the tests to; nullptr: the test device.
inline cl::DeviceContext*& scoped_device() {
  static cl::DeviceContext* context = nullptr;
  return context;
}

// The device the network tests run on: the test device, or a CPU device
// within a ScopedGemmBackend of the host BLAS.
inline cl::DeviceContext& device() {
  return scoped_device() != nullptr ? *scoped_device() : patchseg::testing::cl_test_device();
}

inline std::vector<float> random_values(std::size_t count, float lo, float hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> value(lo, hi);
  std::vector<float> v(count);
  for (auto& x : v) x = value(rng);
  return v;
}

inline std::vector<double> random_doubles(std::size_t count, double lo, double hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> value(lo, hi);
  std::vector<double> v(count);
  for (auto& x : v) x = value(rng);
  return v;
}

// Sets a process-wide choice for one scope and restores the previous one.
template <typename T, T (*Get)(), void (*Set)(T)>
class ScopedChoice {
 public:
  explicit ScopedChoice(T value) : saved_(Get()) { Set(value); }
  ~ScopedChoice() { Set(saved_); }
  ScopedChoice(const ScopedChoice&) = delete;
  ScopedChoice& operator=(const ScopedChoice&) = delete;

 private:
  T saved_;
};

// Runs the enclosing scope's GEMMs on `backend`, restoring the previous
// choice on exit. Tests of GEMM users take both backends. The host BLAS runs
// on CPU devices only: where the test device is another type, device() gives
// a CPU device for the scope (patchseg::testing::cl_cpu_test_device), and
// where none exists runs() is false and the test WARNs why and returns.
class ScopedGemmBackend {
 public:
  explicit ScopedGemmBackend(GemmBackend backend)
      : choice_(backend), host_blas_(backend == GemmBackend::kHostBlas), saved_device_(scoped_device()) {
    if (host_blas_) scoped_device() = patchseg::testing::cl_cpu_test_device();
  }
  ~ScopedGemmBackend() { scoped_device() = saved_device_; }
  ScopedGemmBackend(const ScopedGemmBackend&) = delete;
  ScopedGemmBackend& operator=(const ScopedGemmBackend&) = delete;
  bool runs() const { return !host_blas_ || scoped_device() != nullptr; }

 private:
  ScopedChoice<GemmBackend, gemm_backend, set_gemm_backend> choice_;
  bool host_blas_;
  cl::DeviceContext* saved_device_;
};

// Returns from the enclosing test with the reason as a warning when `scope` cannot run here.
#define PATCHSEG_SKIP_UNLESS_RUNS(scope)               \
  do {                                                 \
    if (!(scope).runs()) {                             \
      WARN(patchseg::testing::no_cpu_device_reason()); \
      return;                                          \
    }                                                  \
  } while (false)

using ScopedConvAlgorithm = ScopedChoice<ConvAlgorithm, conv_algorithm, set_conv_algorithm>;

inline std::vector<double> to_double(const std::vector<float>& v) { return std::vector<double>(v.begin(), v.end()); }

inline Tensor make_tensor(Shape shape, const std::vector<float>& values) { return Tensor(device(), shape, values); }

// Counts the elements outside `tol`; reports the first few with the label.
template <typename T>
void check_close(const std::string& label, const std::vector<float>& got, const std::vector<T>& want, Tolerance tol) {
  INFO(label);
  REQUIRE(got.size() == want.size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (!tol.accepts(got[i], static_cast<double>(want[i])) && bad++ < 5) {
      UNSCOPED_INFO(label << ": element " << i << " device " << got[i] << " reference "
                          << static_cast<double>(want[i]));
    }
  }
  CHECK(bad == 0);
}

// d f / d x_i by central differences at `x` for every i, compared with
// `analytic` under tolerances::kFiniteDifference.
inline void check_finite_differences(const std::string& label,
                                     const std::function<double(const std::vector<double>&)>& f, std::vector<double> x,
                                     const std::vector<double>& analytic) {
  INFO(label);
  REQUIRE(x.size() == analytic.size());
  const double h = tolerances::kFiniteDifferenceStep;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double saved = x[i];
    x[i] = saved + h;
    const double up = f(x);
    x[i] = saved - h;
    const double down = f(x);
    x[i] = saved;
    const double numeric = (up - down) / (2 * h);
    if (!tolerances::kFiniteDifference.accepts(analytic[i], numeric) && bad++ < 5) {
      UNSCOPED_INFO(label << ": element " << i << " analytic " << analytic[i] << " numeric " << numeric);
    }
  }
  CHECK(bad == 0);
}

inline double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace patchseg::nn::testing
