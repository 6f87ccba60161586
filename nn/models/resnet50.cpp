#include "nn/models/resnet50.hpp"

#include "host/core/error.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/global_avg_pool.hpp"

namespace patchseg::nn {

namespace {

constexpr int kStemWidth = 64;
constexpr int kStages = 4;
constexpr int kStageBlocks[kStages] = {3, 4, 6, 3};
constexpr int kStageWidth[kStages] = {64, 128, 256, 512};  // the bottleneck width m
constexpr int kExpansion = 4;                              // a block's output is 4m wide

constexpr std::size_t kStemLayer = 0;  // conv1, then bn1
// A block's layers from its first_layer on, in the order the constructor
// adds them; each convolution's batch norm follows it.
constexpr std::size_t kReduceLayer = 0, kSpatialLayer = 2, kExpandLayer = 4, kShortcutLayer = 6;

const NetworkOptions& resnet50_options(const NetworkOptions& options) {
  if (options.architecture != Architecture::kResNet50)
    throw Error(std::string("ResNet50: the options are those of a ") + architecture_name(options.architecture));
  return options;
}

}  // namespace

std::vector<int> resnet50_channels(const NetworkOptions& options) {
  std::vector<int> channels{scaled_channels(kStemWidth, options.width)};
  for (int s = 0; s < kStages; ++s) {
    channels.push_back(scaled_channels(kStageWidth[s], options.width));
    channels.push_back(scaled_channels(kStageWidth[s] * kExpansion, options.width));
  }
  return channels;
}

ResNet50::ResNet50(cl::DeviceContext& context, NetworkOptions options) : Network(context, resnet50_options(options)) {
  const NetworkOptions& o = this->options();
  const BatchNormOptions& bn = o.batch_norm_options;
  const std::vector<int> channels = resnet50_channels(o);
  auto* stem = add("conv1", std::make_unique<Conv3x3>(context, o.input_channels, channels[0], next_layer_seed()));
  stem->set_input_gradient(false);
  add("bn1", std::make_unique<BatchNorm2d>(context, channels[0], bn, /*relu=*/true));
  int in = channels[0];
  for (int s = 0; s < kStages; ++s) {
    const int mid = channels[1 + 2 * s], out = channels[2 + 2 * s];
    for (int b = 0; b < kStageBlocks[s]; ++b) {
      const std::string name = "layer" + std::to_string(s + 1) + "_" + std::to_string(b) + "_";
      const int stride = s > 0 && b == 0 ? 2 : 1;
      Bottleneck block;
      block.first_layer = layers().size();
      add(name + "conv1", std::make_unique<Conv2d>(context, in, mid, Conv2dGeometry{1, 1}, next_layer_seed()));
      add(name + "bn1", std::make_unique<BatchNorm2d>(context, mid, bn, true));
      if (stride == 1) {
        add(name + "conv2", std::make_unique<Conv3x3>(context, mid, mid, next_layer_seed()));
      } else {
        add(name + "conv2", std::make_unique<Conv2d>(context, mid, mid, Conv2dGeometry{3, stride}, next_layer_seed()));
      }
      add(name + "bn2", std::make_unique<BatchNorm2d>(context, mid, bn, true));
      add(name + "conv3", std::make_unique<Conv2d>(context, mid, out, Conv2dGeometry{1, 1}, next_layer_seed()));
      add(name + "bn3", std::make_unique<BatchNorm2d>(context, out, bn, false));
      if (stride != 1 || in != out) {
        block.projects = true;
        add(name + "shortcut",
            std::make_unique<Conv2d>(context, in, out, Conv2dGeometry{1, stride}, next_layer_seed()));
        add(name + "shortcut_bn", std::make_unique<BatchNorm2d>(context, out, bn, false));
      }
      block.end_layer = layers().size();
      block.join = std::make_unique<ResidualAdd>(context, /*relu=*/true);
      block.input_grad = std::make_unique<ResidualAdd>(context, /*relu=*/false);
      blocks_.push_back(std::move(block));
      in = out;
    }
  }
  add("pool", std::make_unique<GlobalAvgPool>(context));
  head_begin_ = add_classifier_head(in);
}

const Tensor& ResNet50::conv_bn(std::size_t conv_layer, const Tensor& x) {
  Layer& conv = *layers()[conv_layer].layer;
  auto& bn = static_cast<BatchNorm2d&>(*layers()[conv_layer + 1].layer);
  if (mode() == Mode::kEval && bn.relu()) {
    if (auto* conv3x3 = dynamic_cast<Conv3x3*>(&conv)) {
      return timed(conv_layer, Pass::kForward,
                   [&]() -> const Tensor& { return conv3x3->forward_eval_bn_relu(x, &bn); });
    }
  }
  return forward_layer(conv_layer + 1, forward_layer(conv_layer, x));
}

const Tensor& ResNet50::block_forward(Bottleneck& block, const Tensor& x) {
  const std::size_t first = block.first_layer;
  const Tensor* main = &conv_bn(first + kReduceLayer, x);
  main = &conv_bn(first + kSpatialLayer, *main);
  main = &conv_bn(first + kExpandLayer, *main);
  const Tensor* shortcut = block.projects ? &conv_bn(first + kShortcutLayer, x) : &x;
  return timed(first + kExpandLayer + 1, Pass::kForward,
               [&]() -> const Tensor& { return block.join->forward(*main, *shortcut); });
}

const Tensor& ResNet50::block_backward(Bottleneck& block, const Tensor& output_grad) {
  const std::size_t first = block.first_layer;
  const Tensor& sum_grad = timed(first + kExpandLayer + 1, Pass::kBackward,
                                 [&]() -> const Tensor& { return block.join->backward(output_grad); });
  const Tensor* main = &sum_grad;
  for (const std::size_t conv : {kExpandLayer, kSpatialLayer, kReduceLayer})
    main = &backward_layer(first + conv, backward_layer(first + conv + 1, *main));
  const Tensor* shortcut =
      block.projects ? &backward_layer(first + kShortcutLayer, backward_layer(first + kShortcutLayer + 1, sum_grad))
                     : &sum_grad;
  return timed(first + kReduceLayer, Pass::kBackward,
               [&]() -> const Tensor& { return block.input_grad->forward(*main, *shortcut); });
}

const Tensor& ResNet50::forward(const Tensor& input) {
  check_input(input);
  const Tensor* x = &conv_bn(kStemLayer, input);
  for (Bottleneck& block : blocks_) x = &block_forward(block, *x);
  x = &forward_layer(head_begin_ - 1, *x);  // the pool
  for (std::size_t i = head_begin_; i < layers().size(); ++i) x = &forward_layer(i, *x);
  have_forward_ = true;
  count_forward();
  return *x;
}

void ResNet50::run_backward(const Tensor& logits_grad, const LayerDone& on_layer_done) {
  if (!have_forward_) throw Error("ResNet50: backward before forward");
  const auto done = [&](std::size_t end, std::size_t first) {
    if (on_layer_done)
      for (std::size_t i = end; i-- > first;) on_layer_done(i);
  };
  const Tensor* g = &logits_grad;
  for (std::size_t i = layers().size(); i-- > head_begin_;) {
    g = &backward_layer(i, *g);
    done(i + 1, i);
  }
  g = &backward_layer(head_begin_ - 1, *g);  // the pool
  done(head_begin_, blocks_.back().end_layer);
  for (std::size_t b = blocks_.size(); b-- > 0;) {
    g = &block_backward(blocks_[b], *g);
    done(blocks_[b].end_layer, blocks_[b].first_layer);
  }
  backward_layer(kStemLayer, backward_layer(kStemLayer + 1, *g));
  done(blocks_.front().first_layer, 0);
}

}  // namespace patchseg::nn
