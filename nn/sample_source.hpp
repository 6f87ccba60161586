#pragma once
// SampleSource: where the trainer and predict() get their mini-batches. A
// source holds `size()` labelled samples, each a C x R x R grid (NCHW,
// row-major), addressed by id 0 .. size() - 1. Implementations: an in-memory
// tensor (MemorySampleSource); the preprocessed-grid cache and the device
// rasterizer implement the same interface.

#include <cstddef>
#include <vector>

#include "nn/tensor.hpp"

namespace patchseg::nn {

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  virtual std::size_t size() const = 0;
  // 1 x C x R x R: the shape of one sample.
  virtual Shape sample_shape() const = 0;
  // The class of sample `id`, in [0, classes), or -1 for an unlabelled sample.
  virtual int label(std::size_t id) const = 0;
  // Makes `inputs` the ids.size() x C x R x R batch of the samples `ids` (in
  // that order, repeats allowed) on `context` and `labels` their classes.
  // Throws patchseg::Error on an id >= size().
  virtual void batch(cl::DeviceContext& context, const std::vector<std::size_t>& ids, Tensor& inputs,
                     std::vector<int>& labels) = 0;
};

}  // namespace patchseg::nn
