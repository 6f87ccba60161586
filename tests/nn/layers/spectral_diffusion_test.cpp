#include "nn/layers/spectral_diffusion.hpp"

#include "nn/layers/reference/spectral_diffusion_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// A random operator: basis entries in [-1, 1], eigenvalues in [0, 4], masses
// in [0.1, 1] (the layer needs neither orthonormality nor order).
struct DiffusionOperatorValues {
  std::vector<float> basis, eigenvalues, mass;
};

DiffusionOperatorValues random_diffusion_operator(const OpCase& s, std::uint64_t seed) {
  return {random_values(static_cast<std::size_t>(s.n) * s.k, -1, 1, seed), random_values(s.k, 0, 4, seed + 1),
          random_values(s.n, 0.1f, 1, seed + 2)};
}

}  // namespace

TEST_CASE("spectral diffusion forward and backward match the reference", "[nn][spectral_diffusion]") {
  const GemmBackend backend = GENERATE(GemmBackend::kClblast, GemmBackend::kHostBlas);
  const ScopedGemmBackend scoped(backend);
  INFO("GEMM backend " << gemm_backend_name(backend));
  const OpDescription& op = spectral_diffusion_description();
  std::uint64_t seed = 900;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    const DiffusionOperatorValues values = random_diffusion_operator(s, seed += 10);
    const auto times = random_values(s.c, 0, 0.5f, ++seed);
    SpectralDiffusion diffusion(device(), times);
    const Tensor basis = make_tensor(Shape{s.n, s.k, 1, 1}, values.basis);
    const Tensor eigenvalues = make_tensor(Shape{s.k, 1, 1, 1}, values.eigenvalues);
    const Tensor mass = make_tensor(Shape{s.n, 1, 1, 1}, values.mass);
    diffusion.set_operator(basis, eigenvalues, mass);
    const Shape in{s.n, s.c, 1, 1};
    const auto x = random_values(in.count(), op.input_min, op.input_max, ++seed);
    const Tensor x_dev = make_tensor(in, x);
    const Tensor& y = diffusion.forward(x_dev, Mode::kTrain);
    CHECK(y.shape() == in);
    check_close(
        label + " forward", y.download(),
        reference::spectral_diffusion_forward(to_double(x), s.n, s.c, to_double(values.basis), s.k,
                                              to_double(values.eigenvalues), to_double(values.mass), to_double(times)),
        op.forward);
    const auto dy = random_values(y.size(), -1, 1, ++seed);
    const Tensor dy_dev = make_tensor(in, dy);
    const Tensor& dx = diffusion.backward(dy_dev);
    const auto g = reference::spectral_diffusion_backward(to_double(x), s.n, s.c, to_double(values.basis), s.k,
                                                          to_double(values.eigenvalues), to_double(values.mass),
                                                          to_double(times), to_double(dy));
    check_close(label + " input grad", dx.download(), g.input, op.backward);
    check_close(label + " time grad", diffusion.time().grad.download(), g.time, op.backward);
  }
}

TEST_CASE("spectral diffusion reference backward matches finite differences", "[nn][spectral_diffusion][gradient]") {
  const OpDescription& op = spectral_diffusion_description();
  std::uint64_t seed = 60;
  for (const OpCase& s : op.gradient_cases) {
    const auto basis = random_doubles(static_cast<std::size_t>(s.n) * s.k, -1, 1, ++seed);
    const auto eigenvalues = random_doubles(s.k, 0, 4, ++seed);
    const auto mass = random_doubles(s.n, 0.1, 1, ++seed);
    const auto times = random_doubles(s.c, 0.05, 0.5, ++seed);
    const auto x = random_doubles(static_cast<std::size_t>(s.n) * s.c, -1, 1, ++seed);
    const auto r = random_doubles(x.size(), -1, 1, ++seed);
    const auto g = reference::spectral_diffusion_backward(x, s.n, s.c, basis, s.k, eigenvalues, mass, times, r);
    const std::string label = op.name + " " + s.str();
    check_finite_differences(
        label + " d/dx",
        [&](const std::vector<double>& v) {
          return dot(r, reference::spectral_diffusion_forward(v, s.n, s.c, basis, s.k, eigenvalues, mass, times));
        },
        x, g.input);
    check_finite_differences(
        label + " d/dt",
        [&](const std::vector<double>& v) {
          return dot(r, reference::spectral_diffusion_forward(x, s.n, s.c, basis, s.k, eigenvalues, mass, v));
        },
        times, g.time);
  }
}

TEST_CASE("spectral diffusion at time 0 on a full orthonormal basis is the identity", "[nn][spectral_diffusion]") {
  // Two vertices of masses 1 and 4: Phi = M^-1/2 makes Phi^T M Phi = I.
  const Tensor basis = make_tensor(Shape{2, 2, 1, 1}, {1.0f, 0.0f, 0.0f, 0.5f});
  const Tensor eigenvalues = make_tensor(Shape{2, 1, 1, 1}, {0.0f, 3.0f});
  const Tensor mass = make_tensor(Shape{2, 1, 1, 1}, {1.0f, 4.0f});
  SpectralDiffusion diffusion(device(), {0.0f, 1.0f});
  diffusion.set_operator(basis, eigenvalues, mass);
  const Tensor x = make_tensor(Shape{2, 2, 1, 1}, {1.0f, 2.0f, 3.0f, 4.0f});
  const std::vector<float> y = diffusion.forward(x, Mode::kEval).download();
  // Channel 0 (t = 0) unchanged; channel 1 keeps vertex 0's mode (eigenvalue
  // 0) and damps vertex 1's by exp(-3 t).
  CHECK(y[0] == Approx(1.0f));
  CHECK(y[2] == Approx(3.0f));
  CHECK(y[1] == Approx(2.0f).margin(1e-5));
  CHECK(y[3] == Approx(4.0f * std::exp(-3.0f)).margin(1e-5));
}

TEST_CASE("spectral diffusion refuses a mismatched operator, input or time", "[nn][spectral_diffusion]") {
  CHECK_THROWS_AS(SpectralDiffusion(device(), {}), patchseg::Error);
  CHECK_THROWS_AS(SpectralDiffusion(device(), {-1.0f}), patchseg::Error);
  SpectralDiffusion diffusion(device(), {0.1f, 0.2f});
  const Tensor basis(device(), Shape{3, 2, 1, 1});
  const Tensor eigenvalues(device(), Shape{2, 1, 1, 1});
  const Tensor mass(device(), Shape{4, 1, 1, 1});
  CHECK_THROWS_AS(diffusion.set_operator(basis, eigenvalues, mass), patchseg::Error);
  const Tensor mass3(device(), Shape{3, 1, 1, 1});
  diffusion.set_operator(basis, eigenvalues, mass3);
  const Tensor wrong(device(), Shape{3, 3, 1, 1});
  CHECK_THROWS_AS(diffusion.forward(wrong, Mode::kTrain), patchseg::Error);
}
