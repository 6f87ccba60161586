#include "nn/layers/batch_norm2d.hpp"

#include "nn/layers/reference/batch_norm2d_reference.hpp"
#include "nn/layers/reference/relu_reference.hpp"
#include "tests/nn/mirrored_ranks.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// With `relu` the layer is max(bn(x), 0): the reference is the batch norm's,
// then the ReLU's; the gradient reaching the batch norm is masked where the
// device output is 0, so a value within rounding of the kink cannot flip.
void check_batch_norm(const OpCase& s, Mode mode, bool relu, std::uint64_t seed) {
  const OpDescription& op = batch_norm2d_description();
  const bool training = mode == Mode::kTrain;
  const std::string label = op.name + (relu ? " + relu" : "") + (training ? " train " : " eval ") + s.str();
  BatchNorm2d bn(device(), s.c, {}, relu);
  const BatchNormOptions& o = bn.options();
  const Shape in{s.n, s.c, s.h, s.w};
  // Inputs with a channel offset so means are not 0.
  const auto x = random_values(in.count(), op.input_min + 0.5f, op.input_max + 0.5f, seed);
  const auto gamma = random_values(s.c, 0.5f, 1.5f, seed + 1);
  const auto beta = random_values(s.c, -0.5f, 0.5f, seed + 2);
  const auto rmean = random_values(s.c, -0.2f, 0.2f, seed + 3);
  const auto rvar = random_values(s.c, 0.5f, 2.0f, seed + 4);
  bn.gamma().value.upload(gamma);
  bn.beta().value.upload(beta);
  bn.running_mean().upload(rmean);
  bn.running_var().upload(rvar);
  const Tensor x_dev = make_tensor(in, x);
  const Tensor& y = bn.forward(x_dev, mode);
  const auto want = reference::batch_norm2d_forward(to_double(x), s.n, s.c, s.h, s.w, to_double(gamma), to_double(beta),
                                                    to_double(rmean), to_double(rvar), training, o.eps, o.momentum);
  const std::vector<float> y_host = y.download();
  check_close(label + " forward", y_host, relu ? reference::relu_forward(want.output) : want.output, op.forward);
  check_close(label + " running mean", bn.running_mean().download(), want.running_mean, op.forward);
  check_close(label + " running var", bn.running_var().download(), want.running_var, op.forward);
  const auto dy = random_values(in.count(), -1, 1, seed + 5);
  const Tensor dy_dev = make_tensor(in, dy);
  const Tensor& dx = bn.backward(dy_dev);
  const std::vector<double> dy_bn = relu ? reference::relu_backward(to_double(y_host), to_double(dy)) : to_double(dy);
  const auto g = reference::batch_norm2d_backward(to_double(x), s.n, s.c, s.h, s.w, to_double(gamma), want, training,
                                                  o.eps, dy_bn);
  check_close(label + " input grad", dx.download(), g.input, op.backward);
  check_close(label + " gamma grad", bn.gamma().grad.download(), g.gamma, op.backward);
  check_close(label + " beta grad", bn.beta().grad.download(), g.beta, op.backward);
}

}  // namespace

TEST_CASE("batch_norm2d matches the reference in training and evaluation", "[nn][bn]") {
  const bool relu = GENERATE(false, true);
  std::uint64_t seed = 600;
  for (const OpCase& s : batch_norm2d_description().cases) {
    check_batch_norm(s, Mode::kTrain, relu, seed += 10);
    check_batch_norm(s, Mode::kEval, relu, seed += 10);
  }
}

TEST_CASE("batch_norm2d training output has zero mean and unit variance", "[nn][bn]") {
  BatchNorm2d bn(device(), 3);
  const Shape in{4, 3, 5, 5};
  const auto x = random_values(in.count(), 2.0f, 6.0f, 61);
  const Tensor x_dev = make_tensor(in, x);
  const auto y = bn.forward(x_dev, Mode::kTrain).download();
  for (int c = 0; c < 3; ++c) {
    double sum = 0, sq = 0;
    for (int n = 0; n < 4; ++n)
      for (int p = 0; p < 25; ++p) {
        const double v = y[(n * 3 + c) * 25 + p];
        sum += v;
        sq += v * v;
      }
    CHECK(std::abs(sum / 100) < 1e-5);
    CHECK(std::abs(sq / 100 - 1.0) < 1e-3);  // var / (var + eps) with eps = 1e-5
  }
}

TEST_CASE("batch_norm2d reference backward matches finite differences", "[nn][bn][gradient]") {
  const OpDescription& op = batch_norm2d_description();
  const double eps = 1e-5, momentum = 0.1;
  for (bool training : {true, false}) {
    for (const OpCase& s : op.gradient_cases) {
      const std::size_t count = static_cast<std::size_t>(s.n) * s.c * s.h * s.w;
      const auto x = random_doubles(count, -1, 2, 71);
      const auto gamma = random_doubles(s.c, 0.5, 1.5, 72);
      const auto beta = random_doubles(s.c, -0.5, 0.5, 73);
      const auto rmean = random_doubles(s.c, -0.2, 0.2, 74);
      const auto rvar = random_doubles(s.c, 0.5, 2.0, 75);
      const auto r = random_doubles(count, -1, 1, 76);
      auto forward = [&](const std::vector<double>& xv, const std::vector<double>& gv, const std::vector<double>& bv) {
        return reference::batch_norm2d_forward(xv, s.n, s.c, s.h, s.w, gv, bv, rmean, rvar, training, eps, momentum);
      };
      const auto f0 = forward(x, gamma, beta);
      const auto g = reference::batch_norm2d_backward(x, s.n, s.c, s.h, s.w, gamma, f0, training, eps, r);
      const std::string label = op.name + (training ? " train " : " eval ") + s.str();
      check_finite_differences(
          label + " d/dx", [&](const std::vector<double>& v) { return dot(r, forward(v, gamma, beta).output); }, x,
          g.input);
      check_finite_differences(
          label + " d/dgamma", [&](const std::vector<double>& v) { return dot(r, forward(x, v, beta).output); }, gamma,
          g.gamma);
      check_finite_differences(
          label + " d/dbeta", [&](const std::vector<double>& v) { return dot(r, forward(x, gamma, v).output); }, beta,
          g.beta);
    }
  }
}

TEST_CASE("batch_norm2d synchronised over ranks takes the statistics of the whole batch", "[nn][bn][data_parallel]") {
  // Two ranks holding the same part x: the whole batch is [x; x], and each
  // rank's part of every result is that half of the whole batch's.
  const Shape part{3, 4, 5, 5}, whole{6, 4, 5, 5};
  const auto x = random_values(part.count(), -2, 3, 31);
  const auto dy = random_values(part.count(), -1, 1, 37);
  std::vector<float> x2 = x, dy2 = dy;
  x2.insert(x2.end(), x.begin(), x.end());
  dy2.insert(dy2.end(), dy.begin(), dy.end());
  BatchNorm2d single(device(), part.c, {}, /*relu=*/true);
  const Tensor x2_dev = make_tensor(whole, x2), dy2_dev = make_tensor(whole, dy2);
  const std::vector<float> y_whole = single.forward(x2_dev, Mode::kTrain).download();
  const std::vector<float> dx_whole = single.backward(dy2_dev).download();

  MirroredRanks ranks;
  BatchNorm2d synced(device(), part.c, {}, /*relu=*/true);
  synced.set_communicator(&ranks);
  synced.set_rank_samples({part.n, part.n});
  CHECK(synced.synchronised());
  const Tensor x_dev = make_tensor(part, x), dy_dev = make_tensor(part, dy);
  const std::vector<float> y = synced.forward(x_dev, Mode::kTrain).download();
  const std::vector<float> dx = synced.backward(dy_dev).download();
  CHECK(y == std::vector<float>(y_whole.begin(), y_whole.begin() + static_cast<std::ptrdiff_t>(part.count())));
  CHECK(dx == std::vector<float>(dx_whole.begin(), dx_whole.begin() + static_cast<std::ptrdiff_t>(part.count())));
  CHECK(synced.running_mean().download() == single.running_mean().download());
  CHECK(synced.running_var().download() == single.running_var().download());
  CHECK(synced.gamma().grad.download() == single.gamma().grad.download());
  CHECK(synced.beta().grad.download() == single.beta().grad.download());
  // Counts that disagree with the input are refused, not gathered.
  synced.set_rank_samples({part.n + 1, part.n});
  CHECK_THROWS_WITH(synced.forward(x_dev, Mode::kTrain), Catch::Contains("sample counts"));
}
