#pragma once
// MemorySampleSource: samples held in host memory, copied to the device one
// batch at a time.

#include <vector>

#include "nn/sample_source.hpp"

namespace patchseg::nn {

class MemorySampleSource final : public SampleSource {
 public:
  // inputs  N x C x R x R values (sample_shape 1 x C x R x R, N = labels.size())
  // labels  N classes (or -1 when unknown)
  // Throws patchseg::Error when the sizes disagree.
  MemorySampleSource(Shape sample_shape, std::vector<float> inputs, std::vector<int> labels);

  std::size_t size() const override { return labels_.size(); }
  Shape sample_shape() const override { return sample_shape_; }
  int label(std::size_t id) const override { return labels_.at(id); }
  void batch(cl::DeviceContext& context, const std::vector<std::size_t>& ids, Tensor& inputs,
             std::vector<int>& labels) override;

 private:
  Shape sample_shape_;
  std::vector<float> inputs_;
  std::vector<int> labels_;
  std::vector<float> staging_;
};

}  // namespace patchseg::nn
