#pragma once
// Adam (Kingma and Ba 2015) on the device (kernels/nn/adam.cl):
//   m <- beta1 m + (1 - beta1) g,  v <- beta2 v + (1 - beta2) g^2
//   w <- w - rate * m_hat / (sqrt(v_hat) + epsilon),
//   m_hat = m / (1 - beta1^t), v_hat = v / (1 - beta2^t)
// with t the number of steps taken (1 on the first) and both moments starting
// at 0 for each parameter. No weight decay: the refinement network it trains
// is small beside its data (docs/METHOD.md, "The global refinement").

#include <cstdint>
#include <map>
#include <vector>

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

struct AdamOptions {
  float learning_rate = 1e-3f;  // Kingma and Ba's default
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float epsilon = 1e-8f;
};

class Adam {
 public:
  Adam(cl::DeviceContext& context, AdamOptions options = {});

  // One update of every parameter from its current gradient; the step count
  // is shared by all parameters (one call is one step).
  void step(const std::vector<Parameter*>& parameters);
  std::uint64_t steps() const { return steps_; }
  void set_learning_rate(float rate) { options_.learning_rate = rate; }
  const AdamOptions& options() const { return options_; }

  // The first and second moments of a parameter (allocated on its first
  // step), and setting them with the step count, e.g. when resuming.
  struct Moments {
    std::vector<float> mean, square;
  };
  Moments moments(const Parameter& parameter) const;
  void set_moments(const Parameter& parameter, const Moments& moments);
  void set_steps(std::uint64_t steps) { steps_ = steps; }

 private:
  struct State {
    Tensor mean, square;
  };
  State& state(const Parameter& parameter);

  cl::DeviceContext* context_;
  AdamOptions options_;
  std::uint64_t steps_ = 0;
  std::map<const Parameter*, State> state_;
  ::cl::Kernel step_;
};

}  // namespace patchseg::nn
