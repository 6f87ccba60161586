#include "nn/memory_sample_source.hpp"

#include <algorithm>

#include "host/core/error.hpp"

namespace patchseg::nn {

MemorySampleSource::MemorySampleSource(Shape sample_shape, std::vector<float> inputs, std::vector<int> labels)
    : sample_shape_(sample_shape), inputs_(std::move(inputs)), labels_(std::move(labels)) {
  sample_shape_.n = 1;
  if (inputs_.size() != labels_.size() * sample_shape_.sample_size()) {
    throw Error("memory sample source: " + std::to_string(inputs_.size()) + " values for " +
                std::to_string(labels_.size()) + " samples of " + sample_shape_.str());
  }
}

void MemorySampleSource::batch(cl::DeviceContext& context, const std::vector<std::size_t>& ids, Tensor& inputs,
                               std::vector<int>& labels) {
  const std::size_t per = sample_shape_.sample_size();
  staging_.resize(ids.size() * per);
  labels.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] >= labels_.size()) {
      throw Error("memory sample source: sample " + std::to_string(ids[i]) + " of " + std::to_string(labels_.size()));
    }
    std::copy_n(inputs_.begin() + static_cast<std::ptrdiff_t>(ids[i] * per), per,
                staging_.begin() + static_cast<std::ptrdiff_t>(i * per));
    labels[i] = labels_[ids[i]];
  }
  inputs.ensure(context, {static_cast<int>(ids.size()), sample_shape_.c, sample_shape_.h, sample_shape_.w});
  inputs.upload(staging_);
}

}  // namespace patchseg::nn
