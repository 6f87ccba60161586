#include "nn/layers/weighted_softmax_cross_entropy.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

WeightedSoftmaxCrossEntropy::WeightedSoftmaxCrossEntropy(cl::DeviceContext& context)
    : context_(&context),
      forward_(context.kernel("nn/softmax_xent.cl", "softmax_xent_forward")),
      sum_(context.kernel("nn/weighted_xent.cl", "weighted_xent_sum")),
      backward_(context.kernel("nn/weighted_xent.cl", "weighted_xent_backward")) {
  loss_ = Tensor(context, Shape{1, 1, 1, 1});
}

float WeightedSoftmaxCrossEntropy::forward(const Tensor& logits, const std::vector<int>& labels,
                                           const Tensor& weights) {
  const Shape& s = logits.shape();
  const int rows = s.n;
  const int classes = static_cast<int>(s.sample_size());
  if (rows <= 0 || classes <= 0) throw Error("weighted cross-entropy: empty logits " + s.str());
  if (labels.size() != static_cast<std::size_t>(rows) || weights.size() != static_cast<std::size_t>(rows)) {
    throw Error("weighted cross-entropy: " + std::to_string(labels.size()) + " labels and " +
                std::to_string(weights.size()) + " weights for " + std::to_string(rows) + " samples");
  }
  check_class_labels(labels, classes, "weighted cross-entropy");
  logits_shape_ = s;
  classes_ = classes;
  weights_ = &weights;
  if (labels_.size() != labels.size()) labels_ = cl::Buffer<int>(*context_, labels.size());
  labels_.write(labels);
  probabilities_.ensure(*context_, Shape{rows, classes, 1, 1});
  row_loss_.ensure(*context_, Shape{rows, 1, 1, 1});
  PATCHSEG_CL_CHECK(forward_.setArg(0, logits.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(1, labels_.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(2, rows));
  PATCHSEG_CL_CHECK(forward_.setArg(3, classes));
  PATCHSEG_CL_CHECK(forward_.setArg(4, probabilities_.handle()));
  PATCHSEG_CL_CHECK(forward_.setArg(5, row_loss_.handle()));
  context_->enqueue_1d(forward_, rows);
  PATCHSEG_CL_CHECK(sum_.setArg(0, row_loss_.handle()));
  PATCHSEG_CL_CHECK(sum_.setArg(1, weights.handle()));
  PATCHSEG_CL_CHECK(sum_.setArg(2, rows));
  PATCHSEG_CL_CHECK(sum_.setArg(3, loss_.handle()));
  context_->enqueue_1d(sum_, 1);
  return loss_.download()[0];
}

const Tensor& WeightedSoftmaxCrossEntropy::backward() {
  if (weights_ == nullptr) throw Error("weighted cross-entropy: backward before forward");
  logits_grad_.ensure(*context_, logits_shape_);
  PATCHSEG_CL_CHECK(backward_.setArg(0, probabilities_.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(1, labels_.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(2, weights_->handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(3, logits_shape_.n));
  PATCHSEG_CL_CHECK(backward_.setArg(4, classes_));
  PATCHSEG_CL_CHECK(backward_.setArg(5, logits_grad_.handle()));
  context_->enqueue_1d(backward_, logits_shape_.count());
  return logits_grad_;
}

}  // namespace patchseg::nn
