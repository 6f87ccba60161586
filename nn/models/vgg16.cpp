#include "nn/models/vgg16.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "host/core/error.hpp"
#include "nn/layers/conv3x3.hpp"
#include "nn/layers/dropout.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/max_pool2x2.hpp"
#include "nn/layers/relu.hpp"

namespace patchseg::nn {

namespace {

// VGG16 configuration D: convolutions per block and the block's base width.
constexpr int kBlocks = 5;
constexpr int kBlockConvs[kBlocks] = {2, 2, 3, 3, 3};
constexpr int kBlockWidth[kBlocks] = {64, 128, 256, 512, 512};
constexpr int kHeadWidth = 512;  // fc6/fc7 width at multiplier 1 (see the header)
constexpr int kMinChannels = 8;

int scaled(int base, double width) { return std::max(kMinChannels, static_cast<int>(std::lround(base * width))); }

// SplitMix64 of (seed, layer index): independent, reproducible per-layer seeds.
std::uint64_t layer_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<int> vgg16_conv_channels(const Vgg16Options& options) {
  std::vector<int> channels;
  for (int b = 0; b < kBlocks; ++b)
    for (int i = 0; i < kBlockConvs[b]; ++i) channels.push_back(scaled(kBlockWidth[b], options.width));
  return channels;
}

int vgg16_head_hidden(const Vgg16Options& options) {
  return options.head_hidden > 0 ? options.head_hidden : scaled(kHeadWidth, options.width);
}

void validate(const Vgg16Options& o) {
  auto fail = [](const std::string& what) { throw Error("VGG16 options: " + what); };
  if (o.input_channels <= 0) fail("input_channels must be positive, got " + std::to_string(o.input_channels));
  if (o.classes < 2) fail("classes must be at least 2, got " + std::to_string(o.classes));
  if (!(o.width > 0.0) || !std::isfinite(o.width)) fail("width must be positive, got " + std::to_string(o.width));
  if (o.pools < 0 || o.pools > kBlocks) fail("pools must be in [0, 5], got " + std::to_string(o.pools));
  if (o.input_size <= 0 || o.input_size % (1 << o.pools) != 0) {
    fail("input_size " + std::to_string(o.input_size) +
         " is not divisible by 2^pools = " + std::to_string(1 << o.pools) + " (use fewer pools for this grid size)");
  }
  if (o.head_hidden < 0) fail("head_hidden must be >= 0, got " + std::to_string(o.head_hidden));
  if (!(o.dropout >= 0.0f && o.dropout < 1.0f)) fail("dropout must be in [0, 1), got " + std::to_string(o.dropout));
}

std::string describe(const Vgg16Options& o) {
  std::ostringstream s;
  s << "vgg16 width " << o.width << (o.batch_norm ? " bn" : " no-bn") << " input " << o.input_channels << "x"
    << o.input_size << "x" << o.input_size << " pools " << o.pools << " head " << vgg16_head_hidden(o) << " classes "
    << o.classes;
  return s.str();
}

Vgg16::Vgg16(cl::DeviceContext& context, Vgg16Options options) : context_(&context), options_(options) {
  validate(options_);
  const std::vector<int> channels = vgg16_conv_channels(options_);
  std::uint64_t index = 0;  // layer index for seeds
  int in = options_.input_channels;
  int c = 0;
  for (int b = 0; b < kBlocks; ++b) {
    for (int i = 0; i < kBlockConvs[b]; ++i, ++c) {
      const std::string suffix = std::to_string(b + 1) + "_" + std::to_string(i + 1);
      auto conv = std::make_unique<Conv3x3>(context, in, channels[c], layer_seed(options_.seed, index++));
      if (c == 0) conv->set_input_gradient(false);
      add("conv" + suffix, std::move(conv));
      if (options_.batch_norm) {
        add("bn" + suffix,
            std::make_unique<BatchNorm2d>(context, channels[c], options_.batch_norm_options, /*relu=*/true));
      } else {
        add("relu" + suffix, std::make_unique<Relu>(context));
      }
      in = channels[c];
    }
    if (b < options_.pools) add("pool" + std::to_string(b + 1), std::make_unique<MaxPool2x2>(context));
  }
  const int side = options_.input_size >> options_.pools;
  const int features = in * side * side;
  const int hidden = vgg16_head_hidden(options_);
  int f = features;
  for (int fc = 6; fc <= 7; ++fc) {
    const std::string n = std::to_string(fc);
    add("fc" + n, std::make_unique<Linear>(context, f, hidden, layer_seed(options_.seed, index++)));
    add("relu" + n, std::make_unique<Relu>(context));
    if (options_.dropout > 0.0f) {
      add("drop" + n, std::make_unique<Dropout>(context, options_.dropout, layer_seed(options_.seed, index++)));
    }
    f = hidden;
  }
  add("fc8", std::make_unique<Linear>(context, f, options_.classes, layer_seed(options_.seed, index++)));
}

void Vgg16::add(const std::string& name, std::unique_ptr<Layer> layer) {
  named_layers_.push_back({name, layer.get()});
  outputs_.push_back(nullptr);
  owned_.push_back(std::move(layer));
}

Shape Vgg16::input_shape(int batch) const {
  return {batch, options_.input_channels, options_.input_size, options_.input_size};
}

const Tensor& Vgg16::forward(const Tensor& input) {
  const Shape& s = input.shape();
  if (s.n < 1 || s.c != options_.input_channels || s.h != options_.input_size || s.w != options_.input_size) {
    throw Error("VGG16: input is " + s.str() + ", the model expects N x " + input_shape(1).str().substr(2));
  }
  const Tensor* x = &input;
  for (std::size_t i = 0; i < named_layers_.size(); ++i) {
    auto* conv = dynamic_cast<Conv3x3*>(named_layers_[i].layer);
    if (mode_ == Mode::kEval && conv != nullptr) {
      // Inference runs conv and the batch norm + ReLU (or the ReLU) after it
      // as one pass; both layers report its output.
      Layer* next = named_layers_.at(i + 1).layer;
      auto* bn = dynamic_cast<BatchNorm2d*>(next);
      if (bn != nullptr ? !bn->relu() : dynamic_cast<Relu*>(next) == nullptr) {
        throw Error("VGG16: " + named_layers_[i].name + " is not followed by a ReLU");
      }
      x = &conv->forward_eval_bn_relu(*x, bn);
      outputs_[i] = outputs_[i + 1] = x;
      ++i;
      continue;
    }
    x = &named_layers_[i].layer->forward(*x, mode_);
    outputs_[i] = x;
  }
  if (mode_ == Mode::kTrain) ++training_steps_;
  return *x;
}

void Vgg16::backward(const Tensor& logits_grad, const std::function<void(std::size_t layer)>& on_layer_done) {
  if (outputs_.empty() || outputs_.back() == nullptr) throw Error("VGG16: backward before forward");
  const Tensor* g = &logits_grad;
  for (std::size_t i = named_layers_.size(); i-- > 0;) {
    g = &named_layers_[i].layer->backward(*g);
    if (on_layer_done) on_layer_done(i);
  }
}

void Vgg16::set_communicator(Communicator* communicator) {
  for (const NamedLayer& l : named_layers_)
    if (auto* bn = dynamic_cast<BatchNorm2d*>(l.layer)) bn->set_communicator(communicator);
}

void Vgg16::set_rank_samples(const std::vector<int>& samples) {
  for (const NamedLayer& l : named_layers_)
    if (auto* bn = dynamic_cast<BatchNorm2d*>(l.layer)) bn->set_rank_samples(samples);
}

void Vgg16::set_first_sample(std::size_t sample) {
  for (const NamedLayer& l : named_layers_)
    if (auto* d = dynamic_cast<Dropout*>(l.layer)) d->set_first_sample(sample);
}

std::vector<Parameter*> Vgg16::parameters() {
  std::vector<Parameter*> all;
  for (const NamedLayer& l : named_layers_)
    for (Parameter* p : l.layer->parameters()) all.push_back(p);
  return all;
}

std::vector<std::pair<std::string, Parameter*>> Vgg16::named_parameters() {
  std::vector<std::pair<std::string, Parameter*>> all;
  for (const NamedLayer& l : named_layers_)
    for (Parameter* p : l.layer->parameters()) all.emplace_back(l.name + "." + p->name, p);
  return all;
}

std::vector<Vgg16::NamedTensor> Vgg16::state_tensors() {
  std::vector<NamedTensor> all;
  for (const NamedLayer& l : named_layers_) {
    for (Parameter* p : l.layer->parameters()) all.push_back({l.name + "." + p->name, &p->value});
    if (auto* bn = dynamic_cast<BatchNorm2d*>(l.layer)) {
      all.push_back({l.name + ".running_mean", &bn->running_mean()});
      all.push_back({l.name + ".running_var", &bn->running_var()});
    }
  }
  return all;
}

std::size_t Vgg16::parameter_count() {
  std::size_t count = 0;
  for (Parameter* p : parameters()) count += p->value.size();
  return count;
}

void Vgg16::set_training_steps(std::uint64_t steps) {
  training_steps_ = steps;
  for (const NamedLayer& l : named_layers_)
    if (auto* d = dynamic_cast<Dropout*>(l.layer)) d->set_steps(steps);
}

}  // namespace patchseg::nn
