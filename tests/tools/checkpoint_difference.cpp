// checkpoint_difference A.psm B.psm [--each]: the largest relative difference between
// the weights and batch-norm statistics of two checkpoints of one model, and
// the tensor where it is: for each tensor max |a - b| / max |a| (relative to
// the tensor's own scale), a bias's relative to its layer's weights too: a
// convolution's bias before a batch norm gets no gradient (the norm takes it
// away again) and holds rounding noise of order 1e-8 alone. Used by
// the data-parallel tests (tests/tools/mpi_train_test.sh); --each also prints
// every tensor's. Exit 0 with
// "largest relative difference D in TENSOR", 3 when a file cannot be read or
// the checkpoints hold other tensors.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "host/core/error.hpp"
#include "nn/checkpoint.hpp"

int main(int argc, char** argv) {
  const bool each = argc == 4 && std::string(argv[3]) == "--each";
  if (argc != 3 && !each) {
    std::cerr << "usage: checkpoint_difference A.psm B.psm [--each]\n";
    return 2;
  }
  try {
    const patchseg::nn::Checkpoint a = patchseg::nn::read_checkpoint(argv[1]);
    const patchseg::nn::Checkpoint b = patchseg::nn::read_checkpoint(argv[2]);
    double largest = 0.0;
    std::string where = "(none)";
    for (const patchseg::nn::CheckpointTensor& t : a.tensors) {
      if (t.name.ends_with(".velocity")) continue;  // the optimizer's, not the model's
      const patchseg::nn::CheckpointTensor* other = b.find(t.name);
      if (other == nullptr || other->values.size() != t.values.size()) {
        throw patchseg::InputError(argv[2], "has no tensor " + t.name + " of " + t.shape.str());
      }
      double scale = 0.0, difference = 0.0;
      if (t.name.ends_with(".bias")) {
        const patchseg::nn::CheckpointTensor* weight = a.find(t.name.substr(0, t.name.size() - 5) + ".weight");
        for (const float w : weight ? weight->values : std::vector<float>{})
          scale = std::max(scale, std::abs(static_cast<double>(w)));
      }
      for (std::size_t i = 0; i < t.values.size(); ++i) {
        scale = std::max(scale, std::abs(static_cast<double>(t.values[i])));
        difference = std::max(difference, std::abs(static_cast<double>(t.values[i]) - other->values[i]));
      }
      const double relative = scale > 0.0 ? difference / scale : difference;
      if (each) std::printf("%s %.3g (max |a| %.3g)\n", t.name.c_str(), relative, scale);
      if (relative >= largest) {
        largest = relative;
        where = t.name;
      }
    }
    std::printf("largest relative difference %.3g in %s\n", largest, where.c_str());
  } catch (const std::exception& e) {
    std::cerr << "checkpoint_difference: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
