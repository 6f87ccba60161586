#include "nn/layers/max_pool2x2.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

MaxPool2x2::MaxPool2x2(cl::DeviceContext& context)
    : context_(&context),
      forward_(context.kernel("nn/max_pool.cl", "max_pool_2x2_forward")),
      backward_(context.kernel("nn/max_pool.cl", "max_pool_2x2_backward")) {}

const Tensor& MaxPool2x2::forward(const Tensor& input, Mode) {
  const Shape& s = input.shape();
  const Shape out = output_shape(s);
  input_shape_ = s;
  have_forward_ = true;
  output_.ensure(*context_, out);
  if (argmax_.size() != out.count()) argmax_ = cl::Buffer<int>(*context_, out.count());
  const int planes = s.n * s.c;
  PATCHSEG_CL_CHECK(forward_.setArg(0, input.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(1, planes));
  PATCHSEG_CL_CHECK(forward_.setArg(2, s.h));
  PATCHSEG_CL_CHECK(forward_.setArg(3, s.w));
  PATCHSEG_CL_CHECK(forward_.setArg(4, output_.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(5, argmax_.handle()));
  context_->enqueue_2d(forward_, out.h, planes);
  return output_;
}

const Tensor& MaxPool2x2::backward(const Tensor& output_grad) {
  if (!have_forward_) throw Error("max pooling: backward before forward");
  const Shape& s = input_shape_;
  require_shape(output_grad.shape(), output_shape(s), "max_pool2x2 backward");
  input_grad_.ensure(*context_, s);
  const int planes = s.n * s.c;
  PATCHSEG_CL_CHECK(backward_.setArg(0, output_grad.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(1, argmax_.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(2, planes));
  PATCHSEG_CL_CHECK(backward_.setArg(3, s.h));
  PATCHSEG_CL_CHECK(backward_.setArg(4, s.w));
  PATCHSEG_CL_CHECK(backward_.setArg(5, input_grad_.handle()));
  context_->enqueue_2d(backward_, s.h, planes);
  return input_grad_;
}

}  // namespace patchseg::nn
