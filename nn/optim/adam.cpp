#include "nn/optim/adam.hpp"

#include <cmath>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {

Adam::Adam(cl::DeviceContext& context, AdamOptions options)
    : context_(&context), options_(options), step_(context.kernel("nn/adam.cl", "adam_step")) {}

Adam::State& Adam::state(const Parameter& parameter) {
  auto it = state_.find(&parameter);
  if (it == state_.end()) {
    State fresh{Tensor(*context_, parameter.value.shape()), Tensor(*context_, parameter.value.shape())};
    fresh.mean.fill(0.0f);
    fresh.square.fill(0.0f);
    it = state_.emplace(&parameter, std::move(fresh)).first;
  }
  return it->second;
}

void Adam::step(const std::vector<Parameter*>& parameters) {
  ++steps_;
  const double t = static_cast<double>(steps_);
  const double correction1 = 1.0 - std::pow(static_cast<double>(options_.beta1), t);
  const double correction2 = std::sqrt(1.0 - std::pow(static_cast<double>(options_.beta2), t));
  const float step_size = static_cast<float>(options_.learning_rate * correction2 / correction1);
  const float epsilon_hat = static_cast<float>(options_.epsilon * correction2);
  for (Parameter* p : parameters) {
    require_shape(p->grad.shape(), p->value.shape(), "adam: gradient of " + p->name);
    State& s = state(*p);
    PATCHSEG_CL_CHECK(step_.setArg(0, p->value.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(1, p->grad.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(2, s.mean.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(3, s.square.handle()));
    PATCHSEG_CL_CHECK(step_.setArg(4, static_cast<int>(p->value.size())));
    PATCHSEG_CL_CHECK(step_.setArg(5, step_size));
    PATCHSEG_CL_CHECK(step_.setArg(6, options_.beta1));
    PATCHSEG_CL_CHECK(step_.setArg(7, options_.beta2));
    PATCHSEG_CL_CHECK(step_.setArg(8, epsilon_hat));
    context_->enqueue_1d(step_, p->value.size());
  }
}

Adam::Moments Adam::moments(const Parameter& parameter) const {
  const auto it = state_.find(&parameter);
  if (it == state_.end()) throw Error("Adam optimizer: no moments yet for " + parameter.name);
  return {it->second.mean.download(), it->second.square.download()};
}

void Adam::set_moments(const Parameter& parameter, const Moments& moments) {
  if (moments.mean.size() != parameter.value.size() || moments.square.size() != parameter.value.size()) {
    throw Error("Adam optimizer: moments of " + parameter.name + " need " + std::to_string(parameter.value.size()) +
                " values each, got " + std::to_string(moments.mean.size()) + " and " +
                std::to_string(moments.square.size()));
  }
  State& s = state(parameter);
  s.mean.upload(moments.mean);
  s.square.upload(moments.square);
}

}  // namespace patchseg::nn
