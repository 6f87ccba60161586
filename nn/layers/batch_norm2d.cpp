#include "nn/layers/batch_norm2d.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "nn/reduction_work_group.hpp"

namespace patchseg::nn {

BatchNorm2d::BatchNorm2d(cl::DeviceContext& context, int channels, BatchNormOptions options)
    : context_(&context), channels_(channels), options_(options) {
  if (channels <= 0) throw Error("batch_norm2d: channel count must be positive");
  const Shape c_shape{channels, 1, 1, 1};
  gamma_ = {"gamma", Tensor(context, c_shape, std::vector<float>(channels, 1.0f)),
            Tensor(context, c_shape)};
  beta_ = {"beta", Tensor(context, c_shape, std::vector<float>(channels, 0.0f)),
           Tensor(context, c_shape)};
  running_mean_ = Tensor(context, c_shape, std::vector<float>(channels, 0.0f));
  running_var_ = Tensor(context, c_shape, std::vector<float>(channels, 1.0f));
  batch_mean_ = Tensor(context, c_shape, std::vector<float>(channels, 0.0f));
  batch_var_ = Tensor(context, c_shape, std::vector<float>(channels, 1.0f));
  const std::string reduce = reduction_build_options(context);
  stats_ = context.kernel("nn/batch_norm.cl", "batch_norm_stats", reduce);
  forward_ = context.kernel("nn/batch_norm.cl", "batch_norm_forward", reduce);
  update_running_ = context.kernel("nn/batch_norm.cl", "batch_norm_update_running", reduce);
  param_grads_ = context.kernel("nn/batch_norm.cl", "batch_norm_param_grads", reduce);
  backward_input_ = context.kernel("nn/batch_norm.cl", "batch_norm_backward_input", reduce);
}

Shape BatchNorm2d::output_shape(const Shape& input) const {
  if (input.c != channels_) {
    throw Error("batch_norm2d: input has " + std::to_string(input.c) +
                " channels, layer expects " + std::to_string(channels_));
  }
  return input;
}

const Tensor& BatchNorm2d::forward(const Tensor& input, Mode mode) {
  const Shape& s = output_shape(input.shape());
  const int plane = s.h * s.w;
  const int count = s.n * plane;
  if (mode == Mode::kTrain && count == 0) {
    throw Error("batch_norm2d: training needs at least one value per channel");
  }
  input_ = &input;
  mode_ = mode;
  output_.ensure(*context_, s);
  const Tensor& mean = mode == Mode::kTrain ? batch_mean_ : running_mean_;
  const Tensor& var = mode == Mode::kTrain ? batch_var_ : running_var_;
  if (mode == Mode::kTrain) {
    const std::size_t group = reduction_work_group(*context_);
    PATCHSEG_CL_CHECK(stats_.setArg(0, input.handle()));
    PATCHSEG_CL_CHECK(stats_.setArg(1, s.n));
    PATCHSEG_CL_CHECK(stats_.setArg(2, s.c));
    PATCHSEG_CL_CHECK(stats_.setArg(3, plane));
    PATCHSEG_CL_CHECK(stats_.setArg(4, batch_mean_.handle()));
    PATCHSEG_CL_CHECK(stats_.setArg(5, batch_var_.handle()));
    PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(
        stats_, ::cl::NullRange, ::cl::NDRange(group * channels_), ::cl::NDRange(group)));
    PATCHSEG_CL_CHECK(update_running_.setArg(0, batch_mean_.handle()));
    PATCHSEG_CL_CHECK(update_running_.setArg(1, batch_var_.handle()));
    PATCHSEG_CL_CHECK(update_running_.setArg(2, channels_));
    PATCHSEG_CL_CHECK(update_running_.setArg(3, count));
    PATCHSEG_CL_CHECK(update_running_.setArg(4, options_.momentum));
    PATCHSEG_CL_CHECK(update_running_.setArg(5, running_mean_.handle()));
    PATCHSEG_CL_CHECK(update_running_.setArg(6, running_var_.handle()));
    context_->enqueue_1d(update_running_, channels_);
  }
  PATCHSEG_CL_CHECK(forward_.setArg(0, input.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(1, mean.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(2, var.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(3, gamma_.value.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(4, beta_.value.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(5, options_.eps));
  PATCHSEG_CL_CHECK(forward_.setArg(6, s.n));
  PATCHSEG_CL_CHECK(forward_.setArg(7, s.c));
  PATCHSEG_CL_CHECK(forward_.setArg(8, plane));
  PATCHSEG_CL_CHECK(forward_.setArg(9, output_.handle()));
  context_->enqueue_2d(forward_, s.c, s.n);
  return output_;
}

const Tensor& BatchNorm2d::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("batch_norm2d: backward before forward");
  const Shape& s = input_->shape();
  require_shape(output_grad.shape(), s, "batch_norm2d backward");
  const int plane = s.h * s.w;
  input_grad_.ensure(*context_, s);
  // The statistics the forward pass normalised with; in training mode the
  // running update happened after the batch statistics were taken, and the
  // batch tensors still hold them.
  const Tensor& mean = mode_ == Mode::kTrain ? batch_mean_ : running_mean_;
  const Tensor& var = mode_ == Mode::kTrain ? batch_var_ : running_var_;
  const std::size_t group = reduction_work_group(*context_);
  PATCHSEG_CL_CHECK(param_grads_.setArg(0, input_->handle()));
  PATCHSEG_CL_CHECK(param_grads_.setArg(1, output_grad.handle()));
  PATCHSEG_CL_CHECK(param_grads_.setArg(2, mean.handle()));
  PATCHSEG_CL_CHECK(param_grads_.setArg(3, var.handle()));
  PATCHSEG_CL_CHECK(param_grads_.setArg(4, options_.eps));
  PATCHSEG_CL_CHECK(param_grads_.setArg(5, s.n));
  PATCHSEG_CL_CHECK(param_grads_.setArg(6, s.c));
  PATCHSEG_CL_CHECK(param_grads_.setArg(7, plane));
  PATCHSEG_CL_CHECK(param_grads_.setArg(8, gamma_.grad.handle()));
  PATCHSEG_CL_CHECK(param_grads_.setArg(9, beta_.grad.handle()));
  PATCHSEG_CL_CHECK(context_->queue().enqueueNDRangeKernel(
      param_grads_, ::cl::NullRange, ::cl::NDRange(group * channels_), ::cl::NDRange(group)));
  PATCHSEG_CL_CHECK(backward_input_.setArg(0, input_->handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(1, output_grad.handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(2, mean.handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(3, var.handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(4, gamma_.value.handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(5, gamma_.grad.handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(6, beta_.grad.handle()));
  PATCHSEG_CL_CHECK(backward_input_.setArg(7, options_.eps));
  PATCHSEG_CL_CHECK(backward_input_.setArg(8, s.n));
  PATCHSEG_CL_CHECK(backward_input_.setArg(9, s.c));
  PATCHSEG_CL_CHECK(backward_input_.setArg(10, plane));
  PATCHSEG_CL_CHECK(backward_input_.setArg(11, mode_ == Mode::kTrain ? 1 : 0));
  PATCHSEG_CL_CHECK(backward_input_.setArg(12, input_grad_.handle()));
  context_->enqueue_2d(backward_input_, s.c, s.n);
  return input_grad_;
}

}  // namespace patchseg::nn
