#pragma once
// Seeded parameter initialisation, identical on every platform: values come
// from std::mt19937_64 (fully specified by the standard) through a Box-Muller
// transform written here, not from std::normal_distribution (whose algorithm
// varies between standard libraries).

#include <cstdint>
#include <vector>

namespace patchseg::nn {

// `count` samples of N(0, stddev^2).
std::vector<float> normal_values(std::size_t count, double stddev, std::uint64_t seed);

// He (Kaiming) normal initialisation for ReLU networks: stddev sqrt(2 / fan_in).
std::vector<float> he_normal(std::size_t count, int fan_in, std::uint64_t seed);

}  // namespace patchseg::nn
