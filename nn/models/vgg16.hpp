#pragma once
// VGG16, configuration D of Simonyan and Zisserman (2015), on the patch grids:
// thirteen 3 x 3 convolutions (padding 1, stride 1), each followed by an
// optional batch normalization and a ReLU, in five blocks of
//   64, 64 | 128, 128 | 256, 256, 256 | 512, 512, 512 | 512, 512, 512
// channels (times the width multiplier), each block ending in a 2 x 2 max-pool,
// then a classifier head of three fully connected layers:
//   fc6 F -> H, ReLU, dropout;  fc7 H -> H, ReLU, dropout;  fc8 H -> classes
// where F = (last block's channels) * S * S with S = R / 2^pools the final
// feature map side, and H the hidden width (512 * width by default: VGG's
// 4096-wide head was sized for a 7 x 7 x 512 feature map; on 32 x 32 grids
// the five pools leave 1 x 1 x 512, and a head as wide as that feature keeps
// the head at ~3.5% of the parameters; a 4096-wide head would add 19M
// parameters to a 14.7M-parameter feature extractor for 512 inputs).
//
// Input  N x C x R x R grids (C = 31 descriptor channels, R = 32 by default),
// row-major NCHW; output N x classes x 1 x 1 logits (softmax is applied by the
// loss or by predict()). Weights are He-normal from the seed (one derived seed
// per layer), biases 0; results are deterministic on a device.
//
// Layers are named as in VGG: conv<b>_<i>, bn<b>_<i> (the batch norm and the
// ReLU after it in one layer) or, without batch norm, relu<b>_<i>, pool<b>,
// fc6, relu6, drop6, fc7, relu7, drop7, fc8. Parameters are
// "<layer>.weight", "<layer>.bias", "<layer>.gamma", "<layer>.beta"; the
// batch-norm running statistics are "<layer>.running_mean" / ".running_var".

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nn/communicator.hpp"
#include "nn/layers/batch_norm2d.hpp"
#include "nn/layers/layer.hpp"

namespace patchseg::nn {

struct Vgg16Options {
  int input_channels = 31;  // 26 WKS + 4 curvatures + AGD
  int input_size = 32;      // R: grids are R x R; must be divisible by 2^pools
  int classes = 8;          // body parts
  // Channel multiplier: a block's channels are max(8, round(base * width)).
  // 1 is VGG16; 0.25 gives 16 | 32 | 64 | 128 | 128.
  double width = 1.0;
  // Batch normalization after every convolution (VGG16-BN). The paper is
  // silent; on by default since the paper's small, decaying learning rate
  // (1e-3 downwards, plain SGD) trains a 13-convolution stack from scratch
  // far faster with it.
  bool batch_norm = true;
  BatchNormOptions batch_norm_options{};
  // Max-pools kept, 0..5: blocks 1..pools end in a pool, the later blocks run
  // at the resolution R / 2^pools. 5 (VGG16) needs R divisible by 32; fewer
  // pools admit smaller or other grids (e.g. R = 24 with pools = 3).
  int pools = 5;
  // Hidden width H of fc6 and fc7; 0 means max(8, round(512 * width)).
  int head_hidden = 0;
  float dropout = 0.5f;    // drop probability after fc6 and fc7 (VGG's); 0 removes them
  std::uint64_t seed = 1;  // He initialization and dropout masks
};

// The thirteen convolution widths of `options` (after the multiplier).
std::vector<int> vgg16_conv_channels(const Vgg16Options& options);
// The hidden width of fc6/fc7 of `options`.
int vgg16_head_hidden(const Vgg16Options& options);
// Throws patchseg::Error naming the bad option.
void validate(const Vgg16Options& options);
// "vgg16 width 0.25 bn input 31x32x32 pools 5 head 128 classes 8"
std::string describe(const Vgg16Options& options);

class Vgg16 {
 public:
  struct NamedLayer {
    std::string name;  // "conv1_1", "pool1", "fc6", ...
    Layer* layer;
  };
  struct NamedTensor {
    std::string name;  // "conv1_1.weight", "bn1_1.running_mean", ...
    Tensor* tensor;
  };

  Vgg16(cl::DeviceContext& context, Vgg16Options options = {});
  Vgg16(const Vgg16&) = delete;
  Vgg16& operator=(const Vgg16&) = delete;

  const Vgg16Options& options() const { return options_; }
  cl::DeviceContext& context() const { return *context_; }
  // batch x C x R x R.
  Shape input_shape(int batch) const;

  // Training mode: batch statistics and dropout; evaluation mode: running
  // statistics, no dropout. Starts in training mode.
  void set_mode(Mode mode) { mode_ = mode; }
  Mode mode() const { return mode_; }

  // Logits N x classes x 1 x 1 of `input` (N x C x R x R). `input` must stay
  // alive and unchanged until backward().
  const Tensor& forward(const Tensor& input);
  // From d loss / d logits (N x classes x 1 x 1), right after the forward pass
  // of the same batch: sets every parameter's gradient. The gradient with
  // respect to the input grids is not computed (nothing before them learns).
  // `on_layer_done(i)`, when given, runs after layer i's backward pass (i
  // from the last layer down to 0), so its gradients can be sent on while the
  // earlier layers compute theirs.
  void backward(const Tensor& logits_grad, const std::function<void(std::size_t layer)>& on_layer_done = {});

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

  const std::vector<NamedLayer>& layers() const { return named_layers_; }
  // The output of layer i of the last forward pass (nullptr before one).
  const Tensor* layer_output(std::size_t i) const { return outputs_.at(i); }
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

 private:
  void add(const std::string& name, std::unique_ptr<Layer> layer);

  cl::DeviceContext* context_;
  Vgg16Options options_;
  Mode mode_ = Mode::kTrain;
  std::vector<std::unique_ptr<Layer>> owned_;
  std::vector<NamedLayer> named_layers_;
  std::vector<const Tensor*> outputs_;
  std::uint64_t training_steps_ = 0;
};

}  // namespace patchseg::nn
