#pragma once
// Helpers of the model, checkpoint and trainer tests: tiny VGG16 options and
// a synthetic, separable data set.

#include <cstdint>
#include <random>
#include <vector>

#include "nn/memory_sample_source.hpp"
#include "nn/models/vgg16.hpp"

namespace patchseg::nn::testing {

// Width 1/8 (channels 8 | 16 | 32 | 64 | 64, head 64) on C x 32 x 32 grids.
inline Vgg16Options tiny_vgg16(int channels = 8, bool batch_norm = true, std::uint64_t seed = 3) {
  Vgg16Options o;
  o.input_channels = channels;
  o.width = 0.125;
  o.batch_norm = batch_norm;
  o.seed = seed;
  return o;
}

// `per_class` samples of each of `classes` classes, C x R x R each: every
// channel is uniform noise in [-1, 1], and channel (label mod C) of a sample
// of class `label` also carries +1 on the cells of a checkerboard of period
// 2 (label < C) or 4 (label >= C), so the class is visible in the channel
// pattern and nowhere else. Sample order interleaves the classes.
inline MemorySampleSource pattern_dataset(int classes, int per_class, int channels, int size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  const std::size_t plane = static_cast<std::size_t>(size) * size;
  const std::size_t per = plane * channels;
  std::vector<float> inputs;
  std::vector<int> labels;
  for (int s = 0; s < per_class; ++s) {
    for (int label = 0; label < classes; ++label) {
      const std::size_t base = inputs.size();
      inputs.resize(base + per);
      for (std::size_t i = 0; i < per; ++i) inputs[base + i] = noise(rng);
      const int ch = label % channels;
      const int period = label < channels ? 1 : 2;
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
          if (((y / period) + (x / period)) % 2 == 0) inputs[base + ch * plane + y * size + x] += 1.0f;
      labels.push_back(label);
    }
  }
  return MemorySampleSource({1, channels, size, size}, std::move(inputs), std::move(labels));
}

}  // namespace patchseg::nn::testing
