#pragma once
// The finite-difference check the whole-network gradient tests share: central
// differences of a double-precision reference loss at a few entries of a
// parameter, against the analytic gradient.

#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/nn/nn_test_support.hpp"

namespace patchseg::nn::testing {

// Checks the first, middle and last entry of `p` (a parameter named `name`)
// against `analytic`. `loss(&pattern)` is the reference loss at the current
// `p`, reporting the pattern of its ReLUs; an entry whose perturbation changes
// the pattern from `pattern` (a ReLU crosses its kink, where the loss is not
// differentiable) is skipped for the next one. Counts into checked / skipped.
template <typename Loss>
void check_finite_differences(const std::string& name, std::vector<double>& p, const std::vector<double>& analytic,
                              std::uint64_t pattern, const Loss& loss, int& checked, int& skipped) {
  const double h = tolerances::kFiniteDifferenceStep;
  for (std::size_t i : {std::size_t{0}, p.size() / 2, p.size() - 1}) {
    double up = 0.0, down = 0.0;
    for (;; i = (i + 1) % p.size()) {
      const double saved = p[i];
      std::uint64_t pattern_up = 0, pattern_down = 0;
      p[i] = saved + h;
      up = loss(&pattern_up);
      p[i] = saved - h;
      down = loss(&pattern_down);
      p[i] = saved;
      if (pattern_up == pattern && pattern_down == pattern) break;
      ++skipped;
    }
    const double numeric = (up - down) / (2 * h);
    INFO(name << "[" << i << "] analytic " << analytic[i] << " numeric " << numeric);
    CHECK(tolerances::kFiniteDifference.accepts(analytic[i], numeric));
    ++checked;
  }
}

}  // namespace patchseg::nn::testing
