#pragma once
// Batch normalization per channel over N x C x H x W (statistics over n, h, w;
// M = N*H*W values per channel):
//   y = gamma[c] * (x - mean[c]) / sqrt(var[c] + eps) + beta[c]
// Training mode uses the batch mean and biased batch variance and updates the
// running statistics (running = (1 - momentum) running + momentum batch, the
// running variance from the unbiased batch variance); evaluation mode uses the
// running statistics. Backward follows the mode of the last forward: in
// training mode the gradient flows through the batch statistics. Reductions
// go plane by plane, then channel by channel, in a fixed order
// (bit-reproducible on a device).
//
// Synchronised (set_communicator, in data-parallel training): the ranks hold
// consecutive parts of one batch, and the training statistics and their
// gradients are those of the whole batch: the per-plane partials are gathered
// from every rank in rank order and merged as one batch, so each rank gets
// the statistics a single process would compute, bit for bit, and gamma's and
// beta's gradients already summed over the ranks.
//
// With `relu` the layer is max(bn(x), 0), the ReLU that follows a batch norm
// in VGG, in the same passes over memory: its output and the gradient it
// takes are those of the ReLU.

#include <vector>

#include "nn/communicator.hpp"
#include "nn/layers/layer.hpp"

namespace patchseg::nn {

struct BatchNormOptions {
  float eps = 1e-5f;      // added to the variance (PyTorch's default)
  float momentum = 0.1f;  // weight of the batch in the running statistics (PyTorch's default)
};

class BatchNorm2d final : public Layer {
 public:
  // gamma 1, beta 0, running mean 0, running variance 1.
  BatchNorm2d(cl::DeviceContext& context, int channels, BatchNormOptions options = {}, bool relu = false);

  std::string name() const override { return relu_ ? "batch_norm2d_relu" : "batch_norm2d"; }
  Shape output_shape(const Shape& input) const override;
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;
  std::vector<Parameter*> parameters() override { return {&gamma_, &beta_}; }

  int channels() const { return channels_; }
  const BatchNormOptions& options() const { return options_; }
  bool relu() const { return relu_; }
  // Statistics over the batch parts of every rank of `communicator` (nullptr
  // or one rank: this process's batch alone). It must outlive the layer.
  void set_communicator(Communicator* communicator) { communicator_ = communicator; }
  // The samples of each rank's part of the next batch (synchronised: set
  // before every training forward pass; rank r's part is its input).
  void set_rank_samples(std::vector<int> samples) { rank_samples_ = std::move(samples); }
  // True when gamma's and beta's gradients are sums over the ranks already.
  bool synchronised() const { return communicator_ != nullptr && communicator_->size() > 1; }
  Parameter& gamma() { return gamma_; }  // C x 1 x 1 x 1
  Parameter& beta() { return beta_; }    // C x 1 x 1 x 1
  Tensor& running_mean() { return running_mean_; }
  Tensor& running_var() { return running_var_; }
  // Statistics of the last training forward pass (C each).
  const Tensor& batch_mean() const { return batch_mean_; }
  const Tensor& batch_var() const { return batch_var_; }

 private:
  cl::DeviceContext* context_;
  int channels_;
  BatchNormOptions options_;
  bool relu_;
  Parameter gamma_, beta_;
  Tensor running_mean_, running_var_, batch_mean_, batch_var_;
  const Tensor* input_ = nullptr;
  Mode mode_ = Mode::kTrain;
  Tensor output_, input_grad_;
  // The partials of every plane of the whole batch and its sample count:
  // partial_a_ and partial_b_ themselves unless synchronised, else those of
  // every rank, gathered into all_partial_a_ and all_partial_b_.
  struct Partials {
    const Tensor* a;
    const Tensor* b;
    int batch;
  };
  Partials gather_partials(int local_batch);

  Tensor partial_a_, partial_b_;  // one value per (sample, channel) plane
  Communicator* communicator_ = nullptr;
  std::vector<int> rank_samples_;
  Tensor all_partial_a_, all_partial_b_;
  ::cl::Kernel plane_moments_, merge_moments_, forward_, plane_grads_, merge_grads_, backward_input_;
};

}  // namespace patchseg::nn
