#include "nn/predict.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "host/core/error.hpp"
#include "host/core/named_values.hpp"
#include "nn/grid_mirror.hpp"
#include "nn/memory_sample_source.hpp"

namespace patchseg::nn {

namespace {

constexpr NamedValue<TestTimeMirror> kTestTimeMirrorNames[] = {{TestTimeMirror::kOff, "off"},
                                                               {TestTimeMirror::kAverage, "average"}};

// Runs `model` in evaluation mode over `ids` in chunks; calls
// `consume(first, inputs, labels)` with each chunk's batch on the device.
template <typename Consume>
void for_each_chunk(Network& model, SampleSource& source, const std::vector<std::size_t>& ids, int chunk,
                    Consume consume) {
  if (chunk <= 0) throw Error("prediction: chunk must be positive, got " + std::to_string(chunk));
  const Mode saved = model.mode();
  model.set_mode(Mode::kEval);
  Tensor inputs;
  std::vector<int> labels;
  std::vector<std::size_t> part;
  try {
    for (std::size_t first = 0; first < ids.size(); first += static_cast<std::size_t>(chunk)) {
      const std::size_t last = std::min(ids.size(), first + static_cast<std::size_t>(chunk));
      part.assign(ids.begin() + static_cast<std::ptrdiff_t>(first), ids.begin() + static_cast<std::ptrdiff_t>(last));
      source.batch(model.context(), part, inputs, labels);
      consume(first, inputs, labels);
    }
  } catch (...) {
    model.set_mode(saved);
    throw;
  }
  model.set_mode(saved);
}

}  // namespace

std::string to_string(TestTimeMirror mirror) { return name_of(kTestTimeMirrorNames, mirror); }

TestTimeMirror parse_test_time_mirror(const std::string& name) {
  return value_named(kTestTimeMirrorNames, name, "test-time mirror");
}

std::vector<float> softmax_rows(const std::vector<float>& logits, int classes) {
  std::vector<float> p(logits.size());
  for (std::size_t row = 0; row + classes <= logits.size(); row += classes) {  // sample
    double m = logits[row];
    for (int k = 1; k < classes; ++k) m = std::max(m, static_cast<double>(logits[row + k]));
    double sum = 0.0;
    for (int k = 0; k < classes; ++k) sum += std::exp(logits[row + k] - m);
    for (int k = 0; k < classes; ++k) p[row + k] = static_cast<float>(std::exp(logits[row + k] - m) / sum);
  }
  return p;
}

std::vector<int> argmax_rows(const std::vector<float>& values, int classes) {
  std::vector<int> best(values.size() / classes);
  for (std::size_t r = 0; r < best.size(); ++r) {
    const auto row = values.begin() + static_cast<std::ptrdiff_t>(r * classes);
    best[r] = static_cast<int>(std::max_element(row, row + classes) - row);
  }
  return best;
}

std::vector<float> predict(Network& model, SampleSource& source, const std::vector<std::size_t>& ids, int chunk,
                           TestTimeMirror mirror) {
  const int classes = model.options().classes;
  std::vector<float> probabilities(ids.size() * classes);
  std::optional<GridMirror> mirrors;  // its program is built only when used
  if (mirror == TestTimeMirror::kAverage) mirrors.emplace(model.context());
  for_each_chunk(model, source, ids, chunk, [&](std::size_t first, Tensor& inputs, const std::vector<int>&) {
    std::vector<float> p = softmax_rows(model.forward(inputs).download(), classes);
    if (mirrors) {
      mirrors->mirror_all(inputs);
      const std::vector<float> q = softmax_rows(model.forward(inputs).download(), classes);
      for (std::size_t k = 0; k < p.size(); ++k) p[k] = 0.5f * (p[k] + q[k]);
    }
    std::copy(p.begin(), p.end(), probabilities.begin() + static_cast<std::ptrdiff_t>(first * classes));
  });
  return probabilities;
}

std::vector<float> predict(Network& model, const std::vector<float>& inputs, int chunk, TestTimeMirror mirror) {
  const Shape sample = model.input_shape(1);
  if (inputs.size() % sample.sample_size() != 0) {
    throw Error("prediction: " + std::to_string(inputs.size()) + " values are not a whole number of samples of " +
                sample.str());
  }
  const std::size_t n = inputs.size() / sample.sample_size();
  MemorySampleSource source(sample, inputs, std::vector<int>(n, -1));
  std::vector<std::size_t> ids(n);
  std::iota(ids.begin(), ids.end(), std::size_t{0});
  return predict(model, source, ids, chunk, mirror);
}

Evaluation evaluate(Network& model, SampleSource& source, std::vector<std::size_t> ids, int chunk) {
  if (ids.empty()) {
    ids.resize(source.size());
    std::iota(ids.begin(), ids.end(), std::size_t{0});
  }
  const int classes = model.options().classes;
  Evaluation e;
  e.samples = ids.size();
  e.predicted.resize(ids.size());
  double loss = 0.0;
  std::size_t correct = 0;
  for_each_chunk(model, source, ids, chunk, [&](std::size_t first, Tensor& inputs, const std::vector<int>& labels) {
    const std::vector<float> logits = model.forward(inputs).download();
    const std::vector<int> best = argmax_rows(logits, classes);
    for (std::size_t i = 0; i < labels.size(); ++i) {  // sample of the chunk
      if (labels[i] < 0 || labels[i] >= classes) {
        throw Error("scoring: sample " + std::to_string(ids[first + i]) + " has label " + std::to_string(labels[i]));
      }
      const float* z = logits.data() + i * classes;
      double m = z[0];
      for (int k = 1; k < classes; ++k) m = std::max(m, static_cast<double>(z[k]));
      double sum = 0.0;
      for (int k = 0; k < classes; ++k) sum += std::exp(z[k] - m);
      loss += std::log(sum) - (z[labels[i]] - m);
      correct += best[i] == labels[i];
      e.predicted[first + i] = best[i];
    }
  });
  if (e.samples > 0) {
    e.loss = loss / static_cast<double>(e.samples);
    e.accuracy = static_cast<double>(correct) / static_cast<double>(e.samples);
  }
  return e;
}

}  // namespace patchseg::nn
