#pragma once
// Reference inverted dropout with the counter-based mask of
// kernels/nn/dropout.cl: the same hash, the same float comparison, so the
// masks agree bit for bit.

#include <cstdint>
#include <vector>

namespace patchseg::nn::reference {

inline std::uint32_t dropout_hash(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

// The mask key of (seed, step): hashes of the seed's halves and the step.
inline std::uint32_t dropout_key(std::uint64_t seed, std::uint64_t step) {
  const std::uint32_t lo = static_cast<std::uint32_t>(seed);
  const std::uint32_t hi = static_cast<std::uint32_t>(seed >> 32);
  const std::uint32_t s_lo = static_cast<std::uint32_t>(step);
  const std::uint32_t s_hi = static_cast<std::uint32_t>(step >> 32);
  return dropout_hash(lo ^ dropout_hash(hi ^ dropout_hash(s_lo ^ dropout_hash(s_hi + 0x9e3779b9U))));
}

// mask[i] = scale or 0 for `count` elements, the elements first .. first +
// count - 1 of the step's batch; scale = 1 / (1 - p) in float.
inline std::vector<float> dropout_mask(std::size_t count, float p, std::uint32_t key, std::size_t first = 0) {
  const float scale = 1.0f / (1.0f - p);
  std::vector<float> mask(count);
  for (std::size_t i = 0; i < count; ++i) {  // element
    const std::uint32_t h = dropout_hash(static_cast<std::uint32_t>(first + i) ^ key);
    const float u = static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
    mask[i] = u >= p ? scale : 0.0f;
  }
  return mask;
}

// y = x * mask (forward) and dx = dy * mask (backward) are the same product.
template <typename T>
std::vector<T> dropout_apply(const std::vector<T>& x, const std::vector<float>& mask) {
  std::vector<T> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] * static_cast<T>(mask[i]);  // element
  return y;
}

}  // namespace patchseg::nn::reference
