#include "nn/layers/dropout.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"
#include "nn/layers/reference/dropout_reference.hpp"

namespace patchseg::nn {

Dropout::Dropout(cl::DeviceContext& context, float p, std::uint64_t seed)
    : context_(&context),
      p_(p),
      seed_(seed),
      forward_(context.kernel("nn/dropout.cl", "dropout_forward")),
      apply_mask_(context.kernel("nn/dropout.cl", "dropout_apply_mask")) {
  if (!(p >= 0.0f && p < 1.0f)) {
    throw Error("dropout layer: probability " + std::to_string(p) + " is outside [0, 1)");
  }
}

std::uint32_t Dropout::key(std::uint64_t step) const { return reference::dropout_key(seed_, step); }

const Tensor& Dropout::forward(const Tensor& input, Mode mode) {
  mode_ = mode;
  input_shape_ = input.shape();
  output_.ensure(*context_, input.shape());
  if (input.size() == 0) return output_;
  if (mode == Mode::kEval) {
    output_.buffer().copy_from(input.buffer());
    return output_;
  }
  mask_.ensure(*context_, input.shape());
  const int n = static_cast<int>(input.size());
  const float scale = 1.0f / (1.0f - p_);
  // Element indices are 32-bit in the hash, as they are for a single process.
  const auto first = static_cast<cl_uint>(first_sample_ * input.shape().sample_size());
  PATCHSEG_CL_CHECK(forward_.setArg(0, input.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(1, n));
  PATCHSEG_CL_CHECK(forward_.setArg(2, first));
  PATCHSEG_CL_CHECK(forward_.setArg(3, static_cast<cl_uint>(key(step_))));
  PATCHSEG_CL_CHECK(forward_.setArg(4, p_));
  PATCHSEG_CL_CHECK(forward_.setArg(5, scale));
  PATCHSEG_CL_CHECK(forward_.setArg(6, mask_.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(7, output_.handle()));
  context_->enqueue_1d(forward_, input.size());
  ++step_;
  return output_;
}

const Tensor& Dropout::backward(const Tensor& output_grad) {
  require_shape(output_grad.shape(), input_shape_, "dropout backward");
  input_grad_.ensure(*context_, input_shape_);
  if (output_grad.size() == 0) return input_grad_;
  if (mode_ == Mode::kEval) {
    input_grad_.buffer().copy_from(output_grad.buffer());
    return input_grad_;
  }
  const int n = static_cast<int>(output_grad.size());
  PATCHSEG_CL_CHECK(apply_mask_.setArg(0, output_grad.handle()));
  PATCHSEG_CL_CHECK(apply_mask_.setArg(1, mask_.handle()));
  PATCHSEG_CL_CHECK(apply_mask_.setArg(2, n));
  PATCHSEG_CL_CHECK(apply_mask_.setArg(3, input_grad_.handle()));
  context_->enqueue_1d(apply_mask_, output_grad.size());
  return input_grad_;
}

}  // namespace patchseg::nn
