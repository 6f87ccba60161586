#pragma once
// Inverted dropout: in training mode each element is kept with probability
// 1 - p and scaled by 1 / (1 - p), else zeroed; in evaluation mode the layer
// is the identity. The mask of training step t (the t-th training forward
// call, from 0) is a pure function of (seed, t, element index) through a
// counter-based hash (kernels/nn/dropout.cl), so runs are reproducible and the
// C++ reference (reference/dropout_reference.hpp) draws the same mask. The
// element index is that in the step's whole batch: a part of it that starts
// at sample k (set_first_sample, a rank's part in data-parallel training)
// draws what a single process draws for those samples.
// Any shape; output and gradients have the input's shape.

#include <cstdint>

#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class Dropout final : public Layer {
 public:
  // p in [0, 1): the probability of dropping an element.
  Dropout(cl::DeviceContext& context, float p, std::uint64_t seed);

  std::string name() const override { return "dropout"; }
  Shape output_shape(const Shape& input) const override { return input; }
  const Tensor& forward(const Tensor& input, Mode mode) override;
  const Tensor& backward(const Tensor& output_grad) override;

  float probability() const { return p_; }
  std::uint64_t steps() const { return step_; }  // training forward calls so far
  // Continues the mask sequence at training step `steps` (resuming a run).
  void set_steps(std::uint64_t steps) { step_ = steps; }
  // The index in the step's whole batch of the next inputs' first sample (0
  // unless the batch is split over ranks).
  void set_first_sample(std::size_t sample) { first_sample_ = sample; }
  // The mask key of training step `step` (see dropout.cl).
  std::uint32_t key(std::uint64_t step) const;

 private:
  cl::DeviceContext* context_;
  float p_;
  std::uint64_t seed_;
  std::uint64_t step_ = 0;
  std::size_t first_sample_ = 0;
  Mode mode_ = Mode::kEval;
  Shape input_shape_{0, 0, 0, 0};
  Tensor mask_, output_, input_grad_;
  ::cl::Kernel forward_, apply_mask_;
};

}  // namespace patchseg::nn
