#include "nn/init.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace patchseg::nn {

std::vector<float> normal_values(std::size_t count, double stddev, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  // Uniform in (0, 1]: 53 random bits, shifted away from 0 so log() is finite.
  auto uniform = [&rng]() { return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53; };
  std::vector<float> values(count);
  for (std::size_t i = 0; i < count; i += 2) {
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 2.0 * std::numbers::pi * uniform();
    values[i] = static_cast<float>(stddev * radius * std::cos(angle));
    if (i + 1 < count) values[i + 1] = static_cast<float>(stddev * radius * std::sin(angle));
  }
  return values;
}

std::vector<float> he_normal(std::size_t count, int fan_in, std::uint64_t seed) {
  return normal_values(count, std::sqrt(2.0 / static_cast<double>(fan_in)), seed);
}

}  // namespace patchseg::nn
