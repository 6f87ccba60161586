#include "nn/layers/global_avg_pool.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

GlobalAvgPool::GlobalAvgPool(cl::DeviceContext& context)
    : context_(&context),
      forward_(context.kernel("nn/global_avg_pool.cl", "global_avg_pool_forward")),
      backward_(context.kernel("nn/global_avg_pool.cl", "global_avg_pool_backward")) {}

const Tensor& GlobalAvgPool::forward(const Tensor& input, Mode) {
  const Shape& s = input.shape();
  if (s.h * s.w == 0) throw Error("global average pooling: input " + s.str() + " has an empty plane");
  input_shape_ = s;
  have_forward_ = true;
  output_.ensure(*context_, output_shape(s));
  const int planes = s.n * s.c;
  if (planes == 0) return output_;
  cl::set_args(forward_, input.handle(), planes, s.h * s.w, output_.handle());
  context_->enqueue_1d(forward_, planes);
  return output_;
}

const Tensor& GlobalAvgPool::backward(const Tensor& output_grad) {
  if (!have_forward_) throw Error("global average pooling: backward before forward");
  const Shape& s = input_shape_;
  require_shape(output_grad.shape(), output_shape(s), "global_avg_pool backward");
  input_grad_.ensure(*context_, s);
  const int planes = s.n * s.c;
  if (planes == 0) return input_grad_;
  cl::set_args(backward_, output_grad.handle(), planes, s.h * s.w, input_grad_.handle());
  context_->enqueue_1d(backward_, planes);
  return input_grad_;
}

}  // namespace patchseg::nn
