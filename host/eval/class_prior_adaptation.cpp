#include "host/eval/class_prior_adaptation.hpp"

#include <cmath>
#include <string>

#include "host/core/error.hpp"

namespace patchseg {

void adapt_class_prior(VertexProbabilities& probabilities, double exponent) {
  if (!(exponent >= 0.0)) throw Error("class-prior exponent must be >= 0, not " + std::to_string(exponent));
  const int classes = probabilities.classes();
  const std::size_t rows = probabilities.rows();
  if (exponent == 0.0 || rows == 0) return;
  std::vector<double> prior(classes, 0.0);
  for (std::size_t v = 0; v < rows; ++v)
    for (int c = 0; c < classes; ++c) prior[c] += probabilities(v, c);
  std::vector<double> weight(classes);
  for (int c = 0; c < classes; ++c) weight[c] = std::pow(prior[c] / static_cast<double>(rows), exponent);
  for (std::size_t v = 0; v < rows; ++v) {
    float* row = probabilities.row(v);
    double total = 0.0;
    for (int c = 0; c < classes; ++c) total += row[c] * weight[c];
    // A row's positive entries have positive prior, so total > 0 unless the row is all zeros.
    if (total <= 0.0) continue;
    for (int c = 0; c < classes; ++c) row[c] = static_cast<float>(row[c] * weight[c] / total);
  }
}

}  // namespace patchseg
