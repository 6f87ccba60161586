#pragma once
// A communicator for tests without MPI: rank 0 of two ranks whose other rank
// holds the same data as this one (a gather repeats the local part, a sum
// doubles every value), recording the length of each started sum in order.

#include <span>
#include <vector>

#include "nn/communicator.hpp"

namespace patchseg::nn::testing {

class MirroredRanks final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 2; }
  std::vector<float> all_gather(std::span<const float> local, std::span<const int>) override {
    std::vector<float> all(local.begin(), local.end());
    all.insert(all.end(), local.begin(), local.end());
    return all;
  }
  void sum(std::span<double> values) override {
    for (double& v : values) v *= 2;
  }
  void broadcast(std::span<float>, int) override {}
  std::size_t start_sum(std::span<float> values) override {
    started.push_back(values.size());
    pending.push_back(values);
    return pending.size() - 1;
  }
  void progress_sums() override { ++progress_calls; }
  void wait_sums() override {
    for (std::span<float> p : pending)
      for (float& v : p) v *= 2;
    pending.clear();
  }

  std::vector<std::size_t> started;
  std::vector<std::span<float>> pending;
  int progress_calls = 0;
};

}  // namespace patchseg::nn::testing
