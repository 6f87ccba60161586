#pragma once
// What the trainer, inference and checkpoints see of a classifier network:
// its options, forward and backward over a mini-batch, its parameters and
// state tensors. Two architectures implement it, VGG16 (nn/models/vgg16.hpp)
// and ResNet50 (nn/models/resnet50.hpp); both end in the same classifier
// head and scale their channels by the same width multiplier.
//
// Input N x C x R x R grids, row-major NCHW; output N x classes x 1 x 1
// logits (softmax is applied by the loss or by predict()).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nn/communicator.hpp"
#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/layer.hpp"

namespace patchseg::nn {

enum class Architecture {
  kVgg16,     // the paper's network
  kResNet50,  // bottleneck residual network for small images
};

// "vgg16" or "resnet50"; throws patchseg::Error on another name.
Architecture parse_architecture(const std::string& name);
const char* architecture_name(Architecture architecture);  // the inverse

struct NetworkOptions {
  Architecture architecture = Architecture::kVgg16;
  int input_channels = 31;  // 26 WKS + 4 curvatures + AGD
  int input_size = 32;      // R: grids are R x R
  int classes = 8;          // body parts
  // Channel multiplier: a layer's channels are max(8, round(base * width)).
  // 1 is the published network; 0.25 gives VGG16 16 | 32 | 64 | 128 | 128.
  double width = 1.0;
  // Batch normalization after every convolution (VGG16-BN). The paper is
  // silent; on by default since the paper's small, decaying learning rate
  // (1e-3 downwards, plain SGD) trains a 13-convolution stack from scratch
  // far faster with it. ResNet50 always has it.
  bool batch_norm = true;
  BatchNormOptions batch_norm_options{};
  // VGG16 only: max-pools kept, 0..5: blocks 1..pools end in a pool, the
  // later blocks run at the resolution R / 2^pools. 5 (VGG16) needs R
  // divisible by 32; fewer pools admit smaller or other grids.
  int pools = 5;
  // Hidden width H of fc6 and fc7; 0 means max(8, round(512 * width)).
  int head_hidden = 0;
  float dropout = 0.5f;    // drop probability after fc6 and fc7 (VGG's); 0 removes them
  std::uint64_t seed = 1;  // He initialization and dropout masks
};

// max(8, round(base * width)): the channels of a layer of `base` channels at
// multiplier 1.
int scaled_channels(int base, double width);
// The hidden width of fc6/fc7 of `options`.
int head_hidden_width(const NetworkOptions& options);
// The convolution widths of `options` (after the multiplier): VGG16's
// thirteen, ResNet50's stem and each stage's bottleneck and output widths.
std::vector<int> layer_widths(const NetworkOptions& options);
// Throws patchseg::Error naming the bad option.
void validate(const NetworkOptions& options);
// "vgg16 width 0.25 bn input 31x32x32 pools 5 head 128 classes 8"
std::string describe(const NetworkOptions& options);

class Network {
 public:
  struct NamedLayer {
    std::string name;  // "conv1_1", "fc6", ...
    Layer* layer;
  };
  struct NamedTensor {
    std::string name;  // "conv1_1.weight", "bn1_1.running_mean", ...
    Tensor* tensor;
  };

  virtual ~Network() = default;
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  const NetworkOptions& options() const { return options_; }
  cl::DeviceContext& context() const { return *context_; }
  // batch x C x R x R.
  Shape input_shape(int batch) const;

  // Training mode: batch statistics and dropout; evaluation mode: running
  // statistics, no dropout. Starts in training mode.
  void set_mode(Mode mode) { mode_ = mode; }
  Mode mode() const { return mode_; }

  // Logits N x classes x 1 x 1 of `input` (N x C x R x R). `input` must stay
  // alive and unchanged until backward().
  virtual const Tensor& forward(const Tensor& input) = 0;
  // Called with a layer's index (layers()) once its backward pass and those
  // of every later layer are done, from the last layer down to 0, so its
  // gradients can be sent on while the earlier layers compute theirs.
  using LayerDone = std::function<void(std::size_t layer)>;
  // From d loss / d logits (N x classes x 1 x 1), right after the forward pass
  // of the same batch: sets every parameter's gradient. The gradient with
  // respect to the input grids is not computed (nothing before them learns).
  void backward(const Tensor& logits_grad, const LayerDone& on_layer_done = {}) {
    run_backward(logits_grad, on_layer_done);
  }

  // Data-parallel training: the batch norms take their statistics over the
  // batch parts of every rank of `communicator` (nullptr: this process's
  // batch alone; BatchNorm2d::set_communicator). It must outlive the model.
  void set_communicator(Communicator* communicator);
  // The samples of each rank's part of the next batch (with a communicator).
  void set_rank_samples(const std::vector<int>& samples);
  // The index in the whole batch of the next forward pass's first sample
  // (this rank's part of a data-parallel batch starts there): the dropout
  // masks are those of the whole batch.
  void set_first_sample(std::size_t sample);

  // Opt-in profiling: with a timer set, every layer pass runs alone, the
  // device drained before and after it, and the timer gets the layer's index
  // (layers()), the pass and its wall-clock seconds. A pass that runs two
  // layers as one (inference's fused convolution, batch norm and ReLU) is
  // reported under the first; ResNet50 reports a block's residual sum under
  // its expand batch norm (forward and its backward) and the sum of the
  // block's input gradients under its reduce convolution. Without a timer
  // (the default) the passes are enqueued back to back as always.
  enum class Pass { kForward, kBackward };
  using LayerTimer = std::function<void(std::size_t layer, Pass pass, double seconds)>;
  void set_layer_timer(LayerTimer timer) { layer_timer_ = std::move(timer); }

  // Every layer with a name, in construction order.
  const std::vector<NamedLayer>& layers() const { return named_layers_; }
  // Every trainable parameter, in layer order (for the optimizer).
  std::vector<Parameter*> parameters();
  // Every tensor that defines the model's state: parameter values and the
  // batch-norm running statistics, in layer order (for checkpoints).
  std::vector<NamedTensor> state_tensors();
  // Parameters with their qualified names, "conv1_1.weight" etc.
  std::vector<std::pair<std::string, Parameter*>> named_parameters();
  std::size_t parameter_count();

  // Training forward passes so far (the dropout mask counter).
  std::uint64_t training_steps() const { return training_steps_; }
  void set_training_steps(std::uint64_t steps);

 protected:
  // Validates `options`.
  Network(cl::DeviceContext& context, NetworkOptions options);
  virtual void run_backward(const Tensor& logits_grad, const LayerDone& on_layer_done) = 0;
  // Appends a named layer and returns it.
  template <typename L>
  L* add(const std::string& name, std::unique_ptr<L> layer) {
    L* raw = layer.get();
    named_layers_.push_back({name, raw});
    owned_.push_back(std::move(layer));
    return raw;
  }
  // The seed of the next layer that draws random numbers: one derived seed
  // per layer, in construction order.
  std::uint64_t next_layer_seed();
  // fc6 F -> H, ReLU, dropout; fc7 H -> H, ReLU, dropout; fc8 H -> classes,
  // H = head_hidden_width(options); returns the index of its first layer.
  std::size_t add_classifier_head(int features);
  // Throws unless `input` is N x C x R x R (N >= 1) for this network.
  void check_input(const Tensor& input) const;
  // call() (a layer pass returning its output), timed as `layer`'s `pass`
  // where a layer timer is set.
  template <typename Call>
  const Tensor& timed(std::size_t layer, Pass pass, Call&& call) {
    if (!layer_timer_) return call();
    context_->finish();
    const auto start = std::chrono::steady_clock::now();
    const Tensor& out = call();
    context_->finish();
    layer_timer_(layer, pass, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return out;
  }
  // Layer `layer`'s forward pass in the current mode, or its backward, timed.
  const Tensor& forward_layer(std::size_t layer, const Tensor& input) {
    return timed(layer, Pass::kForward,
                 [&]() -> const Tensor& { return named_layers_[layer].layer->forward(input, mode_); });
  }
  const Tensor& backward_layer(std::size_t layer, const Tensor& output_grad) {
    return timed(layer, Pass::kBackward,
                 [&]() -> const Tensor& { return named_layers_[layer].layer->backward(output_grad); });
  }
  // Counts a training forward pass (the dropout masks' step).
  void count_forward() {
    if (mode_ == Mode::kTrain) ++training_steps_;
  }

 private:
  cl::DeviceContext* context_;
  NetworkOptions options_;
  Mode mode_ = Mode::kTrain;
  std::vector<std::unique_ptr<Layer>> owned_;
  std::vector<NamedLayer> named_layers_;
  std::uint64_t seeded_layers_ = 0;
  std::uint64_t training_steps_ = 0;
  LayerTimer layer_timer_;
};

// The network `options.architecture` names.
std::unique_ptr<Network> make_network(cl::DeviceContext& context, const NetworkOptions& options);

}  // namespace patchseg::nn
