#pragma once
// Inference with a network (nn/models/network.hpp): softmax probabilities of many samples, computed in
// chunks (evaluation mode: running batch-norm statistics, no dropout; the
// model's mode is restored afterwards), and the loss and accuracy of a
// labelled set (the trainer's validation).

#include <cstddef>
#include <string>
#include <vector>

#include "nn/models/network.hpp"
#include "nn/sample_source.hpp"

namespace patchseg::nn {

inline constexpr int kDefaultInferenceChunk = 256;  // samples per forward pass

// Test-time augmentation: each grid classified alone, or its probabilities
// averaged with those of its mirror image (nn/grid_mirror.hpp), at twice the
// inference cost.
enum class TestTimeMirror { kOff, kAverage };
std::string to_string(TestTimeMirror mirror);                    // "off", "average"
TestTimeMirror parse_test_time_mirror(const std::string& name);  // throws patchseg::Error

// Probabilities ids.size() x classes, row-major (rows sum to 1), of the
// samples `ids` of `source`, `chunk` samples per forward pass.
std::vector<float> predict(Network& model, SampleSource& source, const std::vector<std::size_t>& ids,
                           int chunk = kDefaultInferenceChunk, TestTimeMirror mirror = TestTimeMirror::kOff);
// The same for host inputs N x C x R x R (N = inputs.size() / (C R R)).
std::vector<float> predict(Network& model, const std::vector<float>& inputs, int chunk = kDefaultInferenceChunk,
                           TestTimeMirror mirror = TestTimeMirror::kOff);

// Row-wise softmax of `rows` x `classes` logits, in double, rounded to float.
std::vector<float> softmax_rows(const std::vector<float>& logits, int classes);
// Index of each row's largest value (the first on ties).
std::vector<int> argmax_rows(const std::vector<float>& values, int classes);

struct Evaluation {
  std::size_t samples = 0;
  double loss = 0.0;           // mean cross-entropy (natural log)
  double accuracy = 0.0;       // fraction of samples whose most probable class is the label
  std::vector<int> predicted;  // per sample
};

// Loss and accuracy on the labelled samples `ids` of `source` (all samples
// when `ids` is empty). Throws patchseg::Error on an unlabelled sample.
Evaluation evaluate(Network& model, SampleSource& source, std::vector<std::size_t> ids = {},
                    int chunk = kDefaultInferenceChunk);

}  // namespace patchseg::nn
