#include "nn/optim/sgd.hpp"

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

Sgd::Sgd(cl::DeviceContext& context, SgdOptions options)
    : context_(&context), options_(options), step_(context.kernel("nn/sgd.cl", "sgd_momentum_step")) {}

void Sgd::step(const std::vector<Parameter*>& parameters) {
  for (Parameter* p : parameters) {
    require_shape(p->grad.shape(), p->value.shape(), "sgd: gradient of " + p->name);
    auto it = velocity_.find(p);
    if (it == velocity_.end()) {
      it = velocity_.emplace(p, Tensor(*context_, p->value.shape())).first;
      it->second.fill(0.0f);
    }
    const int n = static_cast<int>(p->value.size());
    PATCHSEG_CL_CHECK(step_.setArg(0, p->value.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(1, p->grad.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(2, it->second.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(3, n));
    PATCHSEG_CL_CHECK(step_.setArg(4, options_.learning_rate));
    PATCHSEG_CL_CHECK(step_.setArg(5, options_.momentum));
    PATCHSEG_CL_CHECK(step_.setArg(6, options_.weight_decay));
    context_->enqueue_1d(step_, p->value.size());
  }
}

const Tensor& Sgd::velocity(const Parameter& parameter) const {
  const auto it = velocity_.find(&parameter);
  if (it == velocity_.end()) throw Error("SGD optimizer: no velocity yet for " + parameter.name);
  return it->second;
}

void Sgd::set_velocity(const Parameter& parameter, const std::vector<float>& values) {
  if (values.size() != parameter.value.size()) {
    throw Error("SGD optimizer: velocity of " + parameter.name + " needs " + std::to_string(parameter.value.size()) +
                " values, got " + std::to_string(values.size()));
  }
  auto it = velocity_.find(&parameter);
  if (it == velocity_.end()) {
    it = velocity_.emplace(&parameter, Tensor(*context_, parameter.value.shape())).first;
  }
  it->second.upload(values);
}

}  // namespace patchseg::nn
