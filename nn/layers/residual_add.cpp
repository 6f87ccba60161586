#include "nn/layers/residual_add.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

ResidualAdd::ResidualAdd(cl::DeviceContext& context, bool relu)
    : context_(&context),
      relu_(relu),
      forward_(context.kernel("nn/residual_add.cl", "residual_add_forward")),
      backward_(context.kernel("nn/residual_add.cl", "residual_add_backward")) {}

const Tensor& ResidualAdd::forward(const Tensor& a, const Tensor& b) {
  require_shape(b.shape(), a.shape(), "residual add");
  output_.ensure(*context_, a.shape());
  have_forward_ = true;
  if (a.size() == 0) return output_;
  cl::set_args(forward_, a.handle(), b.handle(), static_cast<int>(a.size()), relu_ ? 1 : 0, output_.handle());
  context_->enqueue_1d(forward_, a.size());
  return output_;
}

const Tensor& ResidualAdd::backward(const Tensor& output_grad) {
  if (!have_forward_) throw Error("residual add: backward before forward");
  require_shape(output_grad.shape(), output_.shape(), "residual add backward");
  sum_grad_.ensure(*context_, output_.shape());
  if (output_grad.size() == 0) return sum_grad_;
  cl::set_args(backward_, output_.handle(), output_grad.handle(), static_cast<int>(output_grad.size()), relu_ ? 1 : 0,
               sum_grad_.handle());
  context_->enqueue_1d(backward_, output_grad.size());
  return sum_grad_;
}

}  // namespace patchseg::nn
