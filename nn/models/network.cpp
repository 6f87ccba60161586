#include "nn/models/network.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "nn/layers/dropout.hpp"
#include "nn/layers/linear.hpp"
#include "nn/layers/relu.hpp"
#include "nn/models/resnet50.hpp"
#include "nn/models/vgg16.hpp"

namespace patchseg::nn {

namespace {

constexpr int kHeadWidth = 512;  // fc6/fc7 width at multiplier 1 (nn/models/vgg16.hpp says why)
constexpr int kMinChannels = 8;
constexpr int kVgg16Blocks = 5;  // the most pools VGG16 has

constexpr NamedValue<Architecture> kArchitectureNames[] = {{Architecture::kVgg16, "vgg16"},
                                                           {Architecture::kResNet50, "resnet50"}};

// SplitMix64 of (seed, layer index): independent, reproducible per-layer seeds.
std::uint64_t layer_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

Architecture parse_architecture(const std::string& name) {
  return value_named(kArchitectureNames, name, "network architecture");
}

const char* architecture_name(Architecture architecture) { return name_of(kArchitectureNames, architecture); }

int scaled_channels(int base, double width) {
  return std::max(kMinChannels, static_cast<int>(std::lround(base * width)));
}

int head_hidden_width(const NetworkOptions& options) {
  return options.head_hidden > 0 ? options.head_hidden : scaled_channels(kHeadWidth, options.width);
}

std::vector<int> layer_widths(const NetworkOptions& options) {
  return options.architecture == Architecture::kVgg16 ? vgg16_conv_channels(options) : resnet50_channels(options);
}

void validate(const NetworkOptions& o) {
  const std::string network = o.architecture == Architecture::kVgg16 ? "VGG16" : "ResNet50";
  auto fail = [&network](const std::string& what) { throw Error(network + " options: " + what); };
  if (o.input_channels <= 0) fail("input_channels must be positive, got " + std::to_string(o.input_channels));
  if (o.classes < 2) fail("classes must be at least 2, got " + std::to_string(o.classes));
  if (!(o.width > 0.0) || !std::isfinite(o.width)) fail("width must be positive, got " + std::to_string(o.width));
  if (o.head_hidden < 0) fail("head_hidden must be >= 0, got " + std::to_string(o.head_hidden));
  if (!(o.dropout >= 0.0f && o.dropout < 1.0f)) fail("dropout must be in [0, 1), got " + std::to_string(o.dropout));
  if (o.input_size <= 0) fail("input_size must be positive, got " + std::to_string(o.input_size));
  if (o.architecture == Architecture::kResNet50) {
    if (!o.batch_norm) fail("a residual network needs its batch normalization (batch_norm false was given)");
    return;
  }
  if (o.pools < 0 || o.pools > kVgg16Blocks) fail("pools must be in [0, 5], got " + std::to_string(o.pools));
  if (o.input_size % (1 << o.pools) != 0) {
    fail("input_size " + std::to_string(o.input_size) +
         " is not divisible by 2^pools = " + std::to_string(1 << o.pools) + " (use fewer pools for this grid size)");
  }
}

std::string describe(const NetworkOptions& o) {
  std::ostringstream s;
  s << architecture_name(o.architecture) << " width " << o.width;
  if (o.architecture == Architecture::kVgg16) s << (o.batch_norm ? " bn" : " no-bn");
  s << " input " << o.input_channels << "x" << o.input_size << "x" << o.input_size;
  if (o.architecture == Architecture::kVgg16) s << " pools " << o.pools;
  s << " head " << head_hidden_width(o) << " classes " << o.classes;
  return s.str();
}

Network::Network(cl::DeviceContext& context, NetworkOptions options) : context_(&context), options_(options) {
  validate(options_);
}

Shape Network::input_shape(int batch) const {
  return {batch, options_.input_channels, options_.input_size, options_.input_size};
}

void Network::check_input(const Tensor& input) const {
  const Shape& s = input.shape();
  if (s.n < 1 || s.c != options_.input_channels || s.h != options_.input_size || s.w != options_.input_size) {
    throw Error(std::string(options_.architecture == Architecture::kVgg16 ? "VGG16" : "ResNet50") + ": input is " +
                s.str() + ", the model expects N x " + input_shape(1).str().substr(2));
  }
}

std::uint64_t Network::next_layer_seed() { return layer_seed(options_.seed, seeded_layers_++); }

std::size_t Network::add_classifier_head(int features) {
  const std::size_t first = named_layers_.size();
  const int hidden = head_hidden_width(options_);
  int f = features;
  for (int fc = 6; fc <= 7; ++fc) {
    const std::string n = std::to_string(fc);
    add("fc" + n, std::make_unique<Linear>(*context_, f, hidden, next_layer_seed()));
    add("relu" + n, std::make_unique<Relu>(*context_));
    if (options_.dropout > 0.0f)
      add("drop" + n, std::make_unique<Dropout>(*context_, options_.dropout, next_layer_seed()));
    f = hidden;
  }
  add("fc8", std::make_unique<Linear>(*context_, f, options_.classes, next_layer_seed()));
  return first;
}

std::vector<Parameter*> Network::parameters() {
  std::vector<Parameter*> all;
  for (const NamedLayer& l : named_layers_)
    for (Parameter* p : l.layer->parameters()) all.push_back(p);
  return all;
}

std::vector<std::pair<std::string, Parameter*>> Network::named_parameters() {
  std::vector<std::pair<std::string, Parameter*>> all;
  for (const NamedLayer& l : named_layers_)
    for (Parameter* p : l.layer->parameters()) all.emplace_back(l.name + "." + p->name, p);
  return all;
}

std::vector<Network::NamedTensor> Network::state_tensors() {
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

std::size_t Network::parameter_count() {
  std::size_t count = 0;
  for (Parameter* p : parameters()) count += p->value.size();
  return count;
}

void Network::set_training_steps(std::uint64_t steps) {
  training_steps_ = steps;
  for (const NamedLayer& l : named_layers_)
    if (auto* d = dynamic_cast<Dropout*>(l.layer)) d->set_steps(steps);
}

void Network::set_communicator(Communicator* communicator) {
  for (const NamedLayer& l : named_layers_)
    if (auto* bn = dynamic_cast<BatchNorm2d*>(l.layer)) bn->set_communicator(communicator);
}

void Network::set_rank_samples(const std::vector<int>& samples) {
  for (const NamedLayer& l : named_layers_)
    if (auto* bn = dynamic_cast<BatchNorm2d*>(l.layer)) bn->set_rank_samples(samples);
}

void Network::set_first_sample(std::size_t sample) {
  for (const NamedLayer& l : named_layers_)
    if (auto* d = dynamic_cast<Dropout*>(l.layer)) d->set_first_sample(sample);
}

std::unique_ptr<Network> make_network(cl::DeviceContext& context, const NetworkOptions& options) {
  if (options.architecture == Architecture::kResNet50) return std::make_unique<ResNet50>(context, options);
  return std::make_unique<Vgg16>(context, options);
}

}  // namespace patchseg::nn
