#include "nn/layers/batch_norm2d.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

using cl::set_args;

BatchNorm2d::BatchNorm2d(cl::DeviceContext& context, int channels, BatchNormOptions options, bool relu)
    : context_(&context), channels_(channels), options_(options), relu_(relu) {
  if (channels <= 0) throw Error("batch normalization: channel count must be positive");
  const Shape c_shape{channels, 1, 1, 1};
  gamma_ = {"gamma", Tensor(context, c_shape, std::vector<float>(channels, 1.0f)), Tensor(context, c_shape)};
  beta_ = {"beta", Tensor(context, c_shape, std::vector<float>(channels, 0.0f)), Tensor(context, c_shape)};
  running_mean_ = Tensor(context, c_shape, std::vector<float>(channels, 0.0f));
  running_var_ = Tensor(context, c_shape, std::vector<float>(channels, 1.0f));
  batch_mean_ = Tensor(context, c_shape, std::vector<float>(channels, 0.0f));
  batch_var_ = Tensor(context, c_shape, std::vector<float>(channels, 1.0f));
  plane_moments_ = context.kernel("nn/batch_norm.cl", "batch_norm_plane_moments");
  merge_moments_ = context.kernel("nn/batch_norm.cl", "batch_norm_merge_moments");
  forward_ = context.kernel("nn/batch_norm.cl", "batch_norm_forward");
  plane_grads_ = context.kernel("nn/batch_norm.cl", "batch_norm_plane_grads");
  merge_grads_ = context.kernel("nn/batch_norm.cl", "batch_norm_merge_grads");
  backward_input_ = context.kernel("nn/batch_norm.cl", "batch_norm_backward_input");
}

Shape BatchNorm2d::output_shape(const Shape& input) const {
  if (input.c != channels_) {
    throw Error("batch normalization: input has " + std::to_string(input.c) + " channels, layer expects " +
                std::to_string(channels_));
  }
  return input;
}

const Tensor& BatchNorm2d::forward(const Tensor& input, Mode mode) {
  const Shape& s = output_shape(input.shape());
  const int plane = s.h * s.w;
  const int planes = s.n * s.c;
  if (mode == Mode::kTrain && s.n * plane == 0) {
    throw Error("batch normalization: training needs at least one value per channel");
  }
  input_ = &input;
  mode_ = mode;
  output_.ensure(*context_, s);
  const Tensor& mean = mode == Mode::kTrain ? batch_mean_ : running_mean_;
  const Tensor& var = mode == Mode::kTrain ? batch_var_ : running_var_;
  if (mode == Mode::kTrain) {
    partial_a_.ensure(*context_, {s.n, s.c, 1, 1});
    partial_b_.ensure(*context_, {s.n, s.c, 1, 1});
    set_args(plane_moments_, input.handle(), planes, plane, partial_a_.handle(), partial_b_.handle());
    context_->enqueue_1d(plane_moments_, planes);
    const Partials all = gather_partials(s.n);
    set_args(merge_moments_, all.a->handle(), all.b->handle(), all.batch, s.c, plane, options_.momentum,
             batch_mean_.handle(), batch_var_.handle(), running_mean_.handle(), running_var_.handle());
    context_->enqueue_1d(merge_moments_, channels_);
  }
  set_args(forward_, input.handle(), mean.handle(), var.handle(), gamma_.value.handle(), beta_.value.handle(),
           options_.eps, s.c, planes, plane, relu_ ? 1 : 0, output_.handle());
  context_->enqueue_1d(forward_, planes);
  return output_;
}

const Tensor& BatchNorm2d::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("batch normalization: backward before forward");
  const Shape& s = input_->shape();
  require_shape(output_grad.shape(), s, "batch_norm2d backward");
  const int plane = s.h * s.w;
  const int planes = s.n * s.c;
  input_grad_.ensure(*context_, s);
  partial_a_.ensure(*context_, {s.n, s.c, 1, 1});
  partial_b_.ensure(*context_, {s.n, s.c, 1, 1});
  // The statistics the forward pass normalised with; in training mode the
  // running update happened after the batch statistics were taken, and the
  // batch tensors still hold them.
  const Tensor& mean = mode_ == Mode::kTrain ? batch_mean_ : running_mean_;
  const Tensor& var = mode_ == Mode::kTrain ? batch_var_ : running_var_;
  const int relu = relu_ ? 1 : 0;
  set_args(plane_grads_, input_->handle(), output_.handle(), output_grad.handle(), mean.handle(), s.c, planes, plane,
           relu, partial_a_.handle(), partial_b_.handle());
  context_->enqueue_1d(plane_grads_, planes);
  // In evaluation mode the statistics are fixed: the gradients stay this rank's.
  const Partials all = mode_ == Mode::kTrain ? gather_partials(s.n) : Partials{&partial_a_, &partial_b_, s.n};
  set_args(merge_grads_, all.a->handle(), all.b->handle(), var.handle(), options_.eps, all.batch, s.c,
           gamma_.grad.handle(), beta_.grad.handle());
  context_->enqueue_1d(merge_grads_, channels_);
  set_args(backward_input_, input_->handle(), output_.handle(), output_grad.handle(), mean.handle(), var.handle(),
           gamma_.value.handle(), gamma_.grad.handle(), beta_.grad.handle(), options_.eps, all.batch, s.c, planes,
           plane, relu, mode_ == Mode::kTrain ? 1 : 0, input_grad_.handle());
  context_->enqueue_1d(backward_input_, planes);
  return input_grad_;
}

BatchNorm2d::Partials BatchNorm2d::gather_partials(int local_batch) {
  if (!synchronised()) return {&partial_a_, &partial_b_, local_batch};
  // One gather carries both partials, interleaved per plane; the ranks' parts
  // follow each other in rank order, as their samples do in the whole batch.
  const std::size_t planes = static_cast<std::size_t>(local_batch) * channels_;
  const std::vector<float> a = partial_a_.download(), b = partial_b_.download();
  std::vector<float> local(2 * planes);
  for (std::size_t p = 0; p < planes; ++p) {
    local[2 * p] = a[p];
    local[2 * p + 1] = b[p];
  }
  if (rank_samples_.size() != static_cast<std::size_t>(communicator_->size()) ||
      rank_samples_[communicator_->rank()] != local_batch) {
    throw Error("batch normalization: the ranks' sample counts were not set for this batch");
  }
  std::vector<int> counts;
  for (const int n : rank_samples_) counts.push_back(2 * n * channels_);
  const std::vector<float> all = communicator_->all_gather(local, counts);
  const std::size_t all_planes = all.size() / 2;
  std::vector<float> all_a(all_planes), all_b(all_planes);
  for (std::size_t p = 0; p < all_planes; ++p) {
    all_a[p] = all[2 * p];
    all_b[p] = all[2 * p + 1];
  }
  const int batch = static_cast<int>(all_planes / static_cast<std::size_t>(channels_));
  all_partial_a_.ensure(*context_, {batch, channels_, 1, 1});
  all_partial_b_.ensure(*context_, {batch, channels_, 1, 1});
  all_partial_a_.upload(all_a);
  all_partial_b_.upload(all_b);
  return {&all_partial_a_, &all_partial_b_, batch};
}

}  // namespace patchseg::nn
