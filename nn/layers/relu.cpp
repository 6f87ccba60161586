#include "nn/layers/relu.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

Relu::Relu(cl::DeviceContext& context)
    : context_(&context),
      forward_(context.kernel("nn/relu.cl", "relu_forward")),
      backward_(context.kernel("nn/relu.cl", "relu_backward")) {}

const Tensor& Relu::forward(const Tensor& input, Mode) {
  input_ = &input;
  output_.ensure(*context_, input.shape());
  const int n = static_cast<int>(input.size());
  PATCHSEG_CL_CHECK(forward_.setArg(0, input.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(1, n));
  PATCHSEG_CL_CHECK(forward_.setArg(2, output_.handle()));
  context_->enqueue_1d(forward_, input.size());
  return output_;
}

const Tensor& Relu::backward(const Tensor& output_grad) {
  if (input_ == nullptr) throw Error("ReLU layer: backward before forward");
  require_shape(output_grad.shape(), input_->shape(), "relu backward");
  input_grad_.ensure(*context_, input_->shape());
  const int n = static_cast<int>(output_grad.size());
  PATCHSEG_CL_CHECK(backward_.setArg(0, input_->handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(1, output_grad.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(2, n));
  PATCHSEG_CL_CHECK(backward_.setArg(3, input_grad_.handle()));
  context_->enqueue_1d(backward_, output_grad.size());
  return input_grad_;
}

}  // namespace patchseg::nn
