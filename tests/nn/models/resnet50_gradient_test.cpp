// Full-model check of ResNet50 at width 1/8 on 5 x 9 x 9 inputs (9 -> 9 -> 5
// -> 3 -> 2: every stride-2 layer reads a zero border), batch 2, without
// dropout: a double-precision reference graph assembled from the layer
// references (nn/layers/reference/) runs the same passes; (1) in training
// mode every device parameter gradient matches the reference gradient, (2) the
// reference gradient of selected parameters matches central finite
// differences of the reference loss, and (3) in evaluation mode (running
// statistics, the fused 3 x 3 convolution, batch norm and ReLU) the device
// logits match the reference's.

#include <cmath>

#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/conv2d.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/global_avg_pool.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/reference/batch_norm2d_reference.hpp"
#include "nn/layers/reference/conv2d_reference.hpp"
#include "nn/layers/reference/global_avg_pool_reference.hpp"
#include "nn/layers/reference/linear_reference.hpp"
#include "nn/layers/reference/relu_reference.hpp"
#include "nn/layers/reference/residual_add_reference.hpp"
#include "nn/layers/reference/softmax_cross_entropy_reference.hpp"
#include "nn/layers/relu.hpp"
#include "nn/layers/softmax_cross_entropy.hpp"
#include "nn/models/resnet50.hpp"
#include "tests/nn/models/finite_differences.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

namespace {

// ||device - reference||_2 <= kResNetGradientRelative * ||reference||_2 per
// parameter tensor: float rounding through 53 convolutions and batch
// normalizations over as few as 2 x 2 x 2 values (VGG16's bound, 1e-3, for a
// network four times deeper).
constexpr double kResNetGradientRelative = 4e-3;

enum class NodeKind { kConv, kBatchNorm, kAdd, kPool, kLinear, kRelu };

// One node of the reference graph; `a`, `b` are the nodes it reads (-1: the
// network's input).
struct RefNode {
  NodeKind kind;
  std::string name;
  int a = -1, b = -1;
  Shape in, out;
  int kernel_size = 1, stride = 1;
  std::vector<double> w, bias;  // weight/bias or gamma/beta
  std::vector<double> running_mean, running_var;
  double eps = 0.0;
  bool relu = false;
  std::vector<double> gw, gb;
  Parameter* device_w = nullptr;
  Parameter* device_b = nullptr;
};

std::vector<double> downloaded(const Tensor& t) { return to_double(t.download()); }

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The reference graph of `model` for inputs of shape `in`, from its layers
// in construction order and the wiring nn/models/resnet50.hpp documents.
std::vector<RefNode> reference_graph(ResNet50& model, Shape in) {
  std::vector<RefNode> nodes;
  int block_input = -1, main_path = -1;
  const auto& layers = model.layers();
  auto shape_of = [&nodes, in](int node) { return node < 0 ? in : nodes[node].out; };
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const std::string& name = layers[i].name;
    Layer* layer = layers[i].layer;
    RefNode r;
    r.name = name;
    const bool shortcut = name.find("_shortcut") != std::string::npos;
    if (name.rfind("layer", 0) == 0 && ends_with(name, "_conv1")) block_input = static_cast<int>(nodes.size()) - 1;
    r.a = shortcut && ends_with(name, "_shortcut") ? block_input : static_cast<int>(nodes.size()) - 1;
    r.in = shape_of(r.a);
    if (auto* conv = dynamic_cast<Conv3x3*>(layer)) {
      r.kind = NodeKind::kConv;
      r.kernel_size = 3;
      r.w = downloaded(conv->weight().value);
      r.bias = downloaded(conv->bias().value);
      r.device_w = &conv->weight();
      r.device_b = &conv->bias();
      r.out = {r.in.n, conv->out_channels(), r.in.h, r.in.w};
    } else if (auto* conv2d = dynamic_cast<Conv2d*>(layer)) {
      r.kind = NodeKind::kConv;
      r.kernel_size = conv2d->geometry().kernel_size;
      r.stride = conv2d->geometry().stride;
      r.w = downloaded(conv2d->weight().value);
      r.bias = downloaded(conv2d->bias().value);
      r.device_w = &conv2d->weight();
      r.device_b = &conv2d->bias();
      r.out = conv2d->output_shape(r.in);
    } else if (auto* bn = dynamic_cast<BatchNorm2d*>(layer)) {
      r.kind = NodeKind::kBatchNorm;
      r.w = downloaded(bn->gamma().value);
      r.bias = downloaded(bn->beta().value);
      r.running_mean = downloaded(bn->running_mean());
      r.running_var = downloaded(bn->running_var());
      r.eps = bn->options().eps;
      r.relu = bn->relu();
      r.device_w = &bn->gamma();
      r.device_b = &bn->beta();
      r.out = r.in;
    } else if (dynamic_cast<GlobalAvgPool*>(layer)) {
      r.kind = NodeKind::kPool;
      r.out = {r.in.n, r.in.c, 1, 1};
    } else if (auto* fc = dynamic_cast<Linear*>(layer)) {
      r.kind = NodeKind::kLinear;
      r.w = downloaded(fc->weight().value);
      r.bias = downloaded(fc->bias().value);
      r.device_w = &fc->weight();
      r.device_b = &fc->bias();
      r.out = {r.in.n, fc->out_features(), 1, 1};
    } else if (dynamic_cast<Relu*>(layer)) {
      r.kind = NodeKind::kRelu;
      r.out = r.in;
    } else {
      FAIL("unexpected layer " << name);
    }
    nodes.push_back(std::move(r));
    if (ends_with(name, "_bn3")) main_path = static_cast<int>(nodes.size()) - 1;
    // A block ends after its bn3, or after its shortcut's batch norm: the sum.
    const bool next_is_shortcut = i + 1 < layers.size() && ends_with(layers[i + 1].name, "_shortcut");
    if ((ends_with(name, "_bn3") && !next_is_shortcut) || ends_with(name, "_shortcut_bn")) {
      RefNode add;
      add.kind = NodeKind::kAdd;
      add.name = name.substr(0, name.rfind('_')) + "_add";
      add.a = main_path;
      add.b = ends_with(name, "_shortcut_bn") ? static_cast<int>(nodes.size()) - 1 : block_input;
      add.in = add.out = nodes[main_path].out;
      add.relu = true;
      nodes.push_back(std::move(add));
    }
  }
  return nodes;
}

reference::Conv2dShape conv_shape(const RefNode& node) {
  return {node.in.n, node.in.c, node.in.h, node.in.w, node.out.c, node.kernel_size, node.stride};
}

// The reference logits (training: batch statistics; else the running ones);
// `values` receives every node's output, `bn` every batch norm's forward, and
// `pattern` (if given) a hash of every ReLU's active set: the
// piecewise-linear region the input lies in.
std::vector<double> reference_forward(const std::vector<RefNode>& nodes, const std::vector<double>& input,
                                      bool training, std::vector<std::vector<double>>& values,
                                      std::vector<reference::BatchNormForward<double>>& bn,
                                      std::uint64_t* pattern = nullptr) {
  std::uint64_t hash = 14695981039346656037ull;
  const auto active_set = [&hash](const std::vector<double>& v) {
    for (const double e : v) hash = (hash ^ static_cast<std::uint64_t>(e > 0)) * 1099511628211ull;
  };
  values.assign(nodes.size(), {});
  bn.assign(nodes.size(), {});
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const RefNode& l = nodes[i];
    const std::vector<double>& x = l.a < 0 ? input : values[l.a];
    const Shape& s = l.in;
    switch (l.kind) {
      case NodeKind::kConv:
        values[i] = reference::conv2d_forward(x, conv_shape(l), l.w, l.bias);
        break;
      case NodeKind::kBatchNorm:
        bn[i] = reference::batch_norm2d_forward(x, s.n, s.c, s.h, s.w, l.w, l.bias, l.running_mean, l.running_var,
                                                training, l.eps, 0.1);
        values[i] = l.relu ? reference::relu_forward(bn[i].output) : bn[i].output;
        break;
      case NodeKind::kAdd:
        values[i] = reference::residual_add_forward(x, values[l.b], l.relu);
        break;
      case NodeKind::kPool:
        values[i] = reference::global_avg_pool_forward(x, s.n, s.c, s.h, s.w);
        break;
      case NodeKind::kLinear:
        values[i] = reference::linear_forward(x, s.n, static_cast<int>(s.sample_size()), l.w, l.bias, l.out.c);
        break;
      case NodeKind::kRelu:
        values[i] = reference::relu_forward(x);
        break;
    }
    if (l.relu || l.kind == NodeKind::kRelu) active_set(values[i]);
  }
  if (pattern != nullptr) *pattern = hash;
  return values.back();
}

void accumulate(std::vector<double>& into, const std::vector<double>& g) {
  if (into.empty()) into.assign(g.size(), 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) into[i] += g[i];
}

// Training-mode loss; with `backward`, every node's parameter gradients.
double reference_loss(std::vector<RefNode>& nodes, const std::vector<double>& input, const std::vector<int>& labels,
                      bool backward, std::uint64_t* pattern = nullptr) {
  std::vector<std::vector<double>> values;
  std::vector<reference::BatchNormForward<double>> bn;
  const std::vector<double> logits = reference_forward(nodes, input, true, values, bn, pattern);
  const int rows = static_cast<int>(labels.size());
  const auto loss = reference::softmax_cross_entropy(logits, rows, static_cast<int>(logits.size()) / rows, labels);
  if (!backward) return loss.loss;
  std::vector<std::vector<double>> grads(nodes.size());
  grads.back() = loss.logits_grad;
  for (std::size_t i = nodes.size(); i-- > 0;) {
    RefNode& l = nodes[i];
    const std::vector<double>& x = l.a < 0 ? input : values[l.a];
    const std::vector<double>& dy = grads[i];
    const Shape& s = l.in;
    std::vector<double> dx;
    switch (l.kind) {
      case NodeKind::kConv: {
        auto g = reference::conv2d_backward(x, conv_shape(l), l.w, dy);
        l.gw = g.weight;
        l.gb = g.bias;
        dx = g.input;
        break;
      }
      case NodeKind::kBatchNorm: {
        const std::vector<double> d = l.relu ? reference::relu_backward(bn[i].output, dy) : dy;
        auto g = reference::batch_norm2d_backward(x, s.n, s.c, s.h, s.w, l.w, bn[i], true, l.eps, d);
        l.gw = g.gamma;
        l.gb = g.beta;
        dx = g.input;
        break;
      }
      case NodeKind::kAdd:
        dx = reference::residual_add_backward(values[i], dy, l.relu);
        accumulate(grads[l.b], dx);
        break;
      case NodeKind::kPool:
        dx = reference::global_avg_pool_backward(dy, s.h, s.w);
        break;
      case NodeKind::kLinear: {
        auto g = reference::linear_backward(x, s.n, static_cast<int>(s.sample_size()), l.w, l.out.c, dy);
        l.gw = g.weight;
        l.gb = g.bias;
        dx = g.input;
        break;
      }
      case NodeKind::kRelu:
        dx = reference::relu_backward(x, dy);
        break;
    }
    if (l.a >= 0) accumulate(grads[l.a], dx);
  }
  return loss.loss;
}

double relative_l2_error(const std::vector<float>& got, const std::vector<double>& want) {
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    diff += (got[i] - want[i]) * (got[i] - want[i]);
    norm += want[i] * want[i];
  }
  return norm > 0 ? std::sqrt(diff / norm) : std::sqrt(diff);
}

NetworkOptions tiny_resnet50() {
  NetworkOptions o;
  o.architecture = Architecture::kResNet50;
  o.input_channels = 5;
  o.input_size = 9;
  o.width = 0.125;
  o.dropout = 0.0f;
  o.seed = 31;
  return o;
}

}  // namespace

TEST_CASE("resnet50 gradients match the reference and finite differences", "[nn][resnet50][gradient]") {
  ResNet50 model(device(), tiny_resnet50());
  INFO(describe(model.options()));
  SoftmaxCrossEntropy xent(device());
  const Shape in = model.input_shape(2);
  const std::vector<float> input = random_values(in.count(), -1, 1, 32);
  const std::vector<int> labels = {2, 5};
  const Tensor x = make_tensor(in, input);
  // The reference reads the parameters before the pass (which moves the running statistics).
  std::vector<RefNode> ref = reference_graph(model, in);
  model.set_mode(Mode::kTrain);
  const float device_loss = xent.forward(model.forward(x), labels);
  model.backward(xent.backward());
  const std::vector<double> input_d = to_double(input);
  std::uint64_t pattern = 0;
  const double loss = reference_loss(ref, input_d, labels, true, &pattern);
  CHECK(std::abs(device_loss - loss) <= 1e-4 * std::max(1.0, std::abs(loss)));

  // (1) device vs reference, every parameter tensor (a convolution bias
  // before a batch norm has gradient 0: its float value must be small beside
  // the weight gradient).
  int compared = 0;
  for (const RefNode& l : ref) {
    if (l.device_w == nullptr) continue;
    ++compared;
    const double ew = relative_l2_error(l.device_w->grad.download(), l.gw);
    INFO(l.name << " weight gradient relative L2 error " << ew);
    CHECK(ew <= kResNetGradientRelative);
    if (l.kind == NodeKind::kConv) {
      double bias_norm = 0.0, weight_norm = 0.0;
      for (const float g : l.device_b->grad.download()) bias_norm += static_cast<double>(g) * g;
      for (const double g : l.gw) weight_norm += g * g;
      CHECK(std::sqrt(bias_norm) <= kResNetGradientRelative * std::sqrt(weight_norm));
    } else {
      CHECK(relative_l2_error(l.device_b->grad.download(), l.gb) <= kResNetGradientRelative);
    }
  }
  CHECK(compared == 2 + 16 * 6 + 4 * 2 + 3);  // stem, blocks, projections, head

  // (2) reference vs central finite differences: entries of the stem, a
  // stride-2 3 x 3, a projection, an identity block's last batch norm and fc8.
  // An entry whose perturbation moves a ReLU across its kink is skipped (the
  // loss is not differentiable there): its neighbour is taken instead.
  int checked = 0, skipped = 0;
  for (RefNode& l : ref) {
    if (l.name != "conv1" && l.name != "layer2_0_conv2" && l.name != "layer3_0_shortcut" && l.name != "layer3_1_bn3" &&
        l.name != "fc8")
      continue;
    for (const bool weight : {true, false}) {
      std::vector<double>& p = weight ? l.w : l.bias;
      const std::vector<double> analytic = weight ? l.gw : l.gb;
      check_finite_differences(
          l.name + (weight ? ".w" : ".b"), p, analytic, pattern,
          [&](std::uint64_t* taken) { return reference_loss(ref, input_d, labels, false, taken); }, checked, skipped);
    }
  }
  CHECK(checked == 30);
  CHECK(skipped <= checked / 3);

  // (3) evaluation mode against the reference with the running statistics
  // the training pass left.
  ref = reference_graph(model, in);
  model.set_mode(Mode::kEval);
  const std::vector<float> logits = model.forward(x).download();
  std::vector<std::vector<double>> values;
  std::vector<reference::BatchNormForward<double>> bn;
  check_close("resnet50 evaluation logits", logits, reference_forward(ref, input_d, false, values, bn),
              Tolerance{1e-4, 1e-3});
}
