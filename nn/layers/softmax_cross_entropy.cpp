#include "nn/layers/softmax_cross_entropy.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

SoftmaxCrossEntropy::SoftmaxCrossEntropy(cl::DeviceContext& context)
    : context_(&context),
      forward_(context.kernel("nn/softmax_xent.cl", "softmax_xent_forward")),
      mean_(context.kernel("nn/softmax_xent.cl", "softmax_xent_mean")),
      backward_(context.kernel("nn/softmax_xent.cl", "softmax_xent_backward")) {
  loss_ = Tensor(context, Shape{1, 1, 1, 1});
}

float SoftmaxCrossEntropy::forward(const Tensor& logits, const std::vector<int>& labels) {
  const Shape& s = logits.shape();
  const int rows = s.n;
  const int classes = static_cast<int>(s.sample_size());
  if (rows <= 0 || classes <= 0) throw Error("softmax cross-entropy: empty logits " + s.str());
  if (labels.size() != static_cast<std::size_t>(rows)) {
    throw Error("softmax cross-entropy: " + std::to_string(labels.size()) + " labels for " + std::to_string(rows) +
                " samples");
  }
  check_class_labels(labels, classes, "softmax cross-entropy");
  logits_shape_ = s;
  classes_ = classes;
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
  PATCHSEG_CL_CHECK(mean_.setArg(0, row_loss_.handle()));
  PATCHSEG_CL_CHECK(mean_.setArg(1, rows));
  PATCHSEG_CL_CHECK(mean_.setArg(2, loss_.handle()));
  context_->enqueue_1d(mean_, 1);
  return loss_.download()[0];
}

const Tensor& SoftmaxCrossEntropy::backward(int mean_rows) {
  if (classes_ == 0) throw Error("softmax cross-entropy: backward before forward");
  logits_grad_.ensure(*context_, logits_shape_);
  const int rows = logits_shape_.n;
  PATCHSEG_CL_CHECK(backward_.setArg(0, probabilities_.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(1, labels_.handle()));
  PATCHSEG_CL_CHECK(backward_.setArg(2, rows));
  PATCHSEG_CL_CHECK(backward_.setArg(3, classes_));
  PATCHSEG_CL_CHECK(backward_.setArg(4, mean_rows > 0 ? mean_rows : rows));
  PATCHSEG_CL_CHECK(backward_.setArg(5, logits_grad_.handle()));
  context_->enqueue_1d(backward_, logits_shape_.count());
  return logits_grad_;
}

void check_class_labels(const std::vector<int>& labels, int classes, const std::string& loss_name) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0 || labels[i] >= classes) {
      throw Error(loss_name + ": label " + std::to_string(labels[i]) + " of sample " + std::to_string(i) +
                  " is outside [0, " + std::to_string(classes) + ")");
    }
  }
}

}  // namespace patchseg::nn
