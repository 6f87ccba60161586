#include "nn/models/vgg16.hpp"

#include "host/core/error.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/relu.hpp"

namespace patchseg::nn {

namespace {

// VGG16 configuration D: convolutions per block and the block's base width.
constexpr int kBlocks = 5;
constexpr int kBlockConvs[kBlocks] = {2, 2, 3, 3, 3};
constexpr int kBlockWidth[kBlocks] = {64, 128, 256, 512, 512};

const NetworkOptions& vgg16_options(const NetworkOptions& options) {
  if (options.architecture != Architecture::kVgg16)
    throw Error(std::string("VGG16: the options are those of a ") + architecture_name(options.architecture));
  return options;
}

}  // namespace

std::vector<int> vgg16_conv_channels(const NetworkOptions& options) {
  std::vector<int> channels;
  for (int b = 0; b < kBlocks; ++b)
    for (int i = 0; i < kBlockConvs[b]; ++i) channels.push_back(scaled_channels(kBlockWidth[b], options.width));
  return channels;
}

Vgg16::Vgg16(cl::DeviceContext& context, NetworkOptions options) : Network(context, vgg16_options(options)) {
  const NetworkOptions& o = this->options();
  const std::vector<int> channels = vgg16_conv_channels(o);
  int in = o.input_channels;
  int c = 0;
  for (int b = 0; b < kBlocks; ++b) {
    for (int i = 0; i < kBlockConvs[b]; ++i, ++c) {
      const std::string suffix = std::to_string(b + 1) + "_" + std::to_string(i + 1);
      auto* conv = add("conv" + suffix, std::make_unique<Conv3x3>(context, in, channels[c], next_layer_seed()));
      if (c == 0) conv->set_input_gradient(false);
      if (o.batch_norm) {
        add("bn" + suffix, std::make_unique<BatchNorm2d>(context, channels[c], o.batch_norm_options, /*relu=*/true));
      } else {
        add("relu" + suffix, std::make_unique<Relu>(context));
      }
      in = channels[c];
    }
    if (b < o.pools) add("pool" + std::to_string(b + 1), std::make_unique<MaxPool2x2>(context));
  }
  const int side = o.input_size >> o.pools;
  add_classifier_head(in * side * side);
  outputs_.assign(layers().size(), nullptr);
}

const Tensor& Vgg16::forward(const Tensor& input) {
  check_input(input);
  const std::vector<NamedLayer>& named = layers();
  const Tensor* x = &input;
  for (std::size_t i = 0; i < named.size(); ++i) {
    auto* conv = dynamic_cast<Conv3x3*>(named[i].layer);
    if (mode() == Mode::kEval && conv != nullptr) {
      // Inference runs conv and the batch norm + ReLU (or the ReLU) after it
      // as one pass; both layers report its output.
      Layer* next = named.at(i + 1).layer;
      auto* bn = dynamic_cast<BatchNorm2d*>(next);
      if (bn != nullptr ? !bn->relu() : dynamic_cast<Relu*>(next) == nullptr) {
        throw Error("VGG16: " + named[i].name + " is not followed by a ReLU");
      }
      x = &timed(i, Pass::kForward, [&]() -> const Tensor& { return conv->forward_eval_bn_relu(*x, bn); });
      outputs_[i] = outputs_[i + 1] = x;
      ++i;
      continue;
    }
    x = &forward_layer(i, *x);
    outputs_[i] = x;
  }
  count_forward();
  return *x;
}

void Vgg16::run_backward(const Tensor& logits_grad, const LayerDone& on_layer_done) {
  if (outputs_.empty() || outputs_.back() == nullptr) throw Error("VGG16: backward before forward");
  const Tensor* g = &logits_grad;
  for (std::size_t i = layers().size(); i-- > 0;) {
    g = &backward_layer(i, *g);
    if (on_layer_done) on_layer_done(i);
  }
}

}  // namespace patchseg::nn
