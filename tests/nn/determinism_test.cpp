// Training on one device is bit-reproducible: no kernel uses atomics, every
// reduction has a fixed order, and CLBlast's GEMM kernels are deterministic.

#include <memory>

#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/relu.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/optim/sgd.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

struct TrainResult {
  std::vector<float> losses;
  std::vector<std::vector<float>> weights;
};

// conv - bn - relu - pool - linear, trained for a few SGD steps on fixed data.
TrainResult train_tiny_network() {
  auto& ctx = device();
  Conv3x3 conv(ctx, 3, 4, 11);
  BatchNorm2d bn(ctx, 4);
  Relu relu(ctx);
  MaxPool2x2 pool(ctx);
  Linear fc(ctx, 4 * 3 * 3, 5, 12);
  SoftmaxCrossEntropy loss(ctx);
  Sgd sgd(ctx, SgdOptions{0.05f, 0.9f, 5e-4f});
  std::vector<Parameter*> params;
  for (Layer* layer : std::initializer_list<Layer*>{&conv, &bn, &fc})
    for (Parameter* p : layer->parameters()) params.push_back(p);

  const Shape in{6, 3, 7, 6};
  const Tensor x = make_tensor(in, random_values(in.count(), -1, 1, 13));
  const std::vector<int> labels = {0, 1, 2, 3, 4, 0};
  TrainResult result;
  for (int step = 0; step < 4; ++step) {
    const Tensor& a = conv.forward(x, Mode::kTrain);
    const Tensor& b = bn.forward(a, Mode::kTrain);
    const Tensor& c = relu.forward(b, Mode::kTrain);
    const Tensor& d = pool.forward(c, Mode::kTrain);
    const Tensor& z = fc.forward(d, Mode::kTrain);
    result.losses.push_back(loss.forward(z, labels));
    const Tensor& dz = loss.backward();
    const Tensor& dd = fc.backward(dz);
    const Tensor& dc = pool.backward(dd);
    const Tensor& db = relu.backward(dc);
    const Tensor& da = bn.backward(db);
    conv.backward(da);
    sgd.step(params);
  }
  for (Parameter* p : params) result.weights.push_back(p->value.download());
  return result;
}

}  // namespace

TEST_CASE("training steps are bit-reproducible and reduce the loss", "[nn][determinism]") {
  const TrainResult first = train_tiny_network();
  const TrainResult second = train_tiny_network();
  CHECK(first.losses == second.losses);
  CHECK(first.weights == second.weights);
  INFO("losses " << first.losses[0] << " -> " << first.losses.back());
  CHECK(first.losses.back() < first.losses.front());
}
