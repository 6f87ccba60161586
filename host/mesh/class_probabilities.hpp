#pragma once
// Class probabilities per mesh element: one row of `classes` values per
// vertex or per face, row-major, typed by the element kind like ElementData
// (host/mesh/triangle_mesh.hpp), so per-face rows cannot be passed where
// per-vertex rows are expected.

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "host/mesh/triangle_mesh.hpp"

namespace patchseg {

template <ElementKind Kind>
class ClassProbabilities {
 public:
  ClassProbabilities() = default;
  // rows x classes zeros.
  ClassProbabilities(std::size_t rows, int classes) : classes_(checked(classes)), values_(rows * classes_, 0.0f) {}
  // Takes `values` as whole rows of `classes`; throws Error otherwise.
  ClassProbabilities(std::vector<float> values, int classes) : classes_(checked(classes)), values_(std::move(values)) {
    if (values_.size() % static_cast<std::size_t>(classes_) != 0)
      throw Error(std::to_string(values_.size()) + " probabilities are no whole rows of " + std::to_string(classes_) +
                  " classes");
  }

  std::size_t rows() const { return classes_ == 0 ? 0 : values_.size() / static_cast<std::size_t>(classes_); }
  int classes() const { return classes_; }
  bool empty() const { return values_.empty(); }
  float* row(std::size_t i) { return values_.data() + i * static_cast<std::size_t>(classes_); }
  const float* row(std::size_t i) const { return values_.data() + i * static_cast<std::size_t>(classes_); }
  float& operator()(std::size_t i, int c) { return row(i)[c]; }
  float operator()(std::size_t i, int c) const { return row(i)[c]; }
  // The class of the largest value in row i (the first of equal ones).
  int argmax(std::size_t i) const { return static_cast<int>(std::max_element(row(i), row(i) + classes_) - row(i)); }
  const std::vector<float>& values() const { return values_; }
  std::vector<float>& values() { return values_; }
  bool operator==(const ClassProbabilities&) const = default;

 private:
  static int checked(int classes) {
    if (classes < 1) throw Error("class probabilities need at least one class, not " + std::to_string(classes));
    return classes;
  }
  int classes_ = 0;
  std::vector<float> values_;
};

using VertexProbabilities = ClassProbabilities<ElementKind::kVertex>;
using FaceProbabilities = ClassProbabilities<ElementKind::kFace>;

}  // namespace patchseg
