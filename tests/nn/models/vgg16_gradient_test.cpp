// Full-model gradient check of VGG16 at width 1/8 on 31 x 32 x 32 inputs,
// batch 2, in training mode (batch statistics, dropout): a double-precision
// reference model assembled from the layer references (nn/layers/reference/)
// runs the same forward and backward pass; (1) every device parameter
// gradient matches the reference gradient, and (2) the reference gradient of
// selected parameters matches central finite differences of the reference
// loss in double.

#include <cmath>
#include <memory>

#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/dropout.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/reference/batch_norm2d_reference.hpp"
#include "nn/layers/reference/conv3x3_reference.hpp"
#include "nn/layers/reference/dropout_reference.hpp"
#include "nn/layers/reference/linear_reference.hpp"
#include "nn/layers/reference/max_pool2x2_reference.hpp"
#include "nn/layers/reference/relu_reference.hpp"
#include "nn/layers/reference/softmax_cross_entropy_reference.hpp"
#include "nn/layers/relu.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/models/vgg16.hpp"
#include "tests/nn/models/finite_differences.hpp"
#include "tests/nn/nn_test_support.hpp"
#include "tests/nn/training_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// Device gradient vs double reference gradient, per parameter tensor:
// ||device - reference||_2 <= kModelGradientRelative * ||reference||_2. The
// float device pass accumulates rounding through 13 convolutions, 13 batch
// normalizations over as few as 2 x 2 x 2 values and 3 linear layers; 1e-3
// is ~100x the float epsilon times the depth.
constexpr double kModelGradientRelative = 1e-3;

enum class Kind { kConv, kBatchNorm, kRelu, kPool, kLinear, kDropout };

struct RefLayer {
  Kind kind;
  std::string name;
  Shape in;
  int out = 0;               // output channels / features
  std::vector<double> w, b;  // weight/bias or gamma/beta
  double eps = 0.0;
  bool relu = false;           // a batch norm with its ReLU
  std::vector<float> mask;     // dropout
  std::vector<double> gw, gb;  // gradients of the last backward
  Parameter* device_w = nullptr;
  Parameter* device_b = nullptr;
};

std::vector<double> download_double(const Tensor& t) { return to_double(t.download()); }

// The reference model of `model` (after a device training forward, so the
// dropout masks of that pass are known).
std::vector<RefLayer> reference_of(Vgg16& model, Shape in) {
  std::vector<RefLayer> layers;
  for (std::size_t i = 0; i < model.layers().size(); ++i) {
    const auto& named = model.layers()[i];
    RefLayer r;
    r.name = named.name;
    r.in = in;
    if (auto* conv = dynamic_cast<Conv3x3*>(named.layer)) {
      r.kind = Kind::kConv;
      r.out = conv->out_channels();
      r.w = download_double(conv->weight().value);
      r.b = download_double(conv->bias().value);
      r.device_w = &conv->weight();
      r.device_b = &conv->bias();
    } else if (auto* bn = dynamic_cast<BatchNorm2d*>(named.layer)) {
      r.kind = Kind::kBatchNorm;
      r.w = download_double(bn->gamma().value);
      r.b = download_double(bn->beta().value);
      r.eps = bn->options().eps;
      r.relu = bn->relu();
      r.device_w = &bn->gamma();
      r.device_b = &bn->beta();
    } else if (dynamic_cast<Relu*>(named.layer)) {
      r.kind = Kind::kRelu;
    } else if (dynamic_cast<MaxPool2x2*>(named.layer)) {
      r.kind = Kind::kPool;
    } else if (auto* fc = dynamic_cast<Linear*>(named.layer)) {
      r.kind = Kind::kLinear;
      r.out = fc->out_features();
      r.w = download_double(fc->weight().value);
      r.b = download_double(fc->bias().value);
      r.device_w = &fc->weight();
      r.device_b = &fc->bias();
    } else if (auto* drop = dynamic_cast<Dropout*>(named.layer)) {
      r.kind = Kind::kDropout;
      r.mask = reference::dropout_mask(in.count(), drop->probability(), drop->key(drop->steps() - 1));
    } else {
      FAIL("unknown layer " << named.name);
    }
    layers.push_back(std::move(r));
    in = model.layer_output(i)->shape();
  }
  return layers;
}

// Training-mode loss of the reference; with `backward`, also every layer's
// parameter gradients. `pattern` (if given) receives a hash of every ReLU's
// active set and every pool's argmax: the piecewise-linear region the input
// lies in.
double reference_loss(std::vector<RefLayer>& layers, const std::vector<double>& input, const std::vector<int>& labels,
                      bool backward, std::uint64_t* pattern = nullptr) {
  std::uint64_t hash = 14695981039346656037ull;
  auto mix = [&hash](std::uint64_t v) { hash = (hash ^ v) * 1099511628211ull; };
  std::vector<std::vector<double>> inputs;
  std::vector<reference::BatchNormForward<double>> bn(layers.size());
  std::vector<std::vector<int>> argmax(layers.size());
  std::vector<double> x = input;
  auto relu = [&mix](const std::vector<double>& v) {
    for (const double e : v) mix(e > 0);
    return reference::relu_forward(v);
  };
  for (std::size_t i = 0; i < layers.size(); ++i) {
    RefLayer& l = layers[i];
    const Shape s = l.in;
    inputs.push_back(x);
    switch (l.kind) {
      case Kind::kConv:
        x = reference::conv3x3_forward(x, s.n, s.c, s.h, s.w, l.w, l.b, l.out);
        break;
      case Kind::kBatchNorm: {
        const std::vector<double> zeros(s.c, 0.0), ones(s.c, 1.0);
        bn[i] = reference::batch_norm2d_forward(x, s.n, s.c, s.h, s.w, l.w, l.b, zeros, ones, true, l.eps, 0.1);
        x = l.relu ? relu(bn[i].output) : bn[i].output;
        break;
      }
      case Kind::kRelu:
        x = relu(x);
        break;
      case Kind::kPool: {
        auto r = reference::max_pool2x2_forward(x, s.n, s.c, s.h, s.w);
        for (const int a : r.argmax) mix(static_cast<std::uint64_t>(a));
        argmax[i] = r.argmax;
        x = r.output;
        break;
      }
      case Kind::kLinear:
        x = reference::linear_forward(x, s.n, static_cast<int>(s.sample_size()), l.w, l.b, l.out);
        break;
      case Kind::kDropout:
        x = reference::dropout_apply(x, l.mask);
        break;
    }
  }
  const int classes = static_cast<int>(x.size() / labels.size());
  const auto loss = reference::softmax_cross_entropy(x, static_cast<int>(labels.size()), classes, labels);
  if (pattern != nullptr) *pattern = hash;
  if (!backward) return loss.loss;
  std::vector<double> dy = loss.logits_grad;
  for (std::size_t i = layers.size(); i-- > 0;) {
    RefLayer& l = layers[i];
    const Shape s = l.in;
    const std::vector<double>& xi = inputs[i];
    switch (l.kind) {
      case Kind::kConv: {
        auto g = reference::conv3x3_backward(xi, s.n, s.c, s.h, s.w, l.w, l.out, dy);
        l.gw = g.weight;
        l.gb = g.bias;
        dy = g.input;
        break;
      }
      case Kind::kBatchNorm: {
        if (l.relu) dy = reference::relu_backward(bn[i].output, dy);
        auto g = reference::batch_norm2d_backward(xi, s.n, s.c, s.h, s.w, l.w, bn[i], true, l.eps, dy);
        l.gw = g.gamma;
        l.gb = g.beta;
        dy = g.input;
        break;
      }
      case Kind::kRelu:
        dy = reference::relu_backward(xi, dy);
        break;
      case Kind::kPool:
        dy = reference::max_pool2x2_backward(argmax[i], dy, xi.size());
        break;
      case Kind::kLinear: {
        auto g = reference::linear_backward(xi, s.n, static_cast<int>(s.sample_size()), l.w, l.out, dy);
        l.gw = g.weight;
        l.gb = g.bias;
        dy = g.input;
        break;
      }
      case Kind::kDropout:
        dy = reference::dropout_apply(dy, l.mask);
        break;
    }
  }
  return loss.loss;
}

double relative_l2(const std::vector<float>& got, const std::vector<double>& want) {
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    diff += (got[i] - want[i]) * (got[i] - want[i]);
    norm += want[i] * want[i];
  }
  return norm > 0 ? std::sqrt(diff / norm) : std::sqrt(diff);
}

void check_model_gradients(bool batch_norm) {
  Vgg16Options o = tiny_vgg16(31, batch_norm, 21);
  INFO(describe(o));
  Vgg16 model(device(), o);
  SoftmaxCrossEntropy xent(device());
  const Shape in = model.input_shape(2);
  const std::vector<float> input = random_values(in.count(), -1, 1, 22);
  const std::vector<int> labels = {3, 6};
  const Tensor x = make_tensor(in, input);
  model.set_mode(Mode::kTrain);
  const float device_loss = xent.forward(model.forward(x), labels);
  model.backward(xent.backward());

  std::vector<RefLayer> ref = reference_of(model, in);
  const std::vector<double> input_d = to_double(input);
  std::uint64_t pattern = 0;
  const double loss = reference_loss(ref, input_d, labels, true, &pattern);
  CHECK(std::abs(device_loss - loss) <= 1e-4 * std::max(1.0, std::abs(loss)));

  // (1) device vs reference, every parameter tensor.
  for (const RefLayer& l : ref) {
    if (l.device_w == nullptr) continue;
    const double ew = relative_l2(l.device_w->grad.download(), l.gw);
    const double eb = relative_l2(l.device_b->grad.download(), l.gb);
    // A convolution bias before batch normalization has gradient 0 exactly
    // (the normalization removes the mean); there the float result is
    // rounding noise, which must be small beside the weight gradient.
    const bool redundant = batch_norm && l.kind == Kind::kConv;
    INFO(l.name << " relative L2 error: weight " << ew << " bias " << eb);
    CHECK(ew <= kModelGradientRelative);
    if (redundant) {
      double norm = 0.0;
      for (const float g : l.device_b->grad.download()) norm += static_cast<double>(g) * g;
      double weight_norm = 0.0;
      for (const double g : l.gw) weight_norm += g * g;
      CHECK(std::sqrt(norm) <= kModelGradientRelative * std::sqrt(weight_norm));
    } else {
      CHECK(eb <= kModelGradientRelative);
    }
  }

  // (2) reference vs central finite differences, a few entries of the first,
  // a middle and the last convolution, a batch norm and every linear layer.
  // An entry whose perturbation crosses a ReLU kink or changes a pool's
  // argmax is skipped (the loss is not differentiable across it): its
  // neighbour is taken instead.
  int checked = 0, skipped = 0;
  for (RefLayer& l : ref) {
    const bool pick = l.name == "conv1_1" || l.name == "conv3_2" || l.name == "conv5_3" || l.name == "bn4_1" ||
                      l.kind == Kind::kLinear;
    if (!pick) continue;
    for (const bool weight : {true, false}) {
      std::vector<double>& p = weight ? l.w : l.b;
      const std::vector<double> analytic = weight ? l.gw : l.gb;
      check_finite_differences(
          l.name + (weight ? ".w" : ".b"), p, analytic, pattern,
          [&](std::uint64_t* taken) { return reference_loss(ref, input_d, labels, false, taken); }, checked, skipped);
    }
  }
  CHECK(checked >= 30);
  CHECK(skipped <= checked / 3);
}

}  // namespace

TEST_CASE("vgg16 gradients match the reference and finite differences", "[nn][vgg16][gradient]") {
  SECTION("with batch normalization") { check_model_gradients(true); }
  SECTION("without batch normalization") { check_model_gradients(false); }
}
