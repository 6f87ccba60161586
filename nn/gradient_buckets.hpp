#pragma once
// GradientBuckets: the gradients of one step summed over the ranks of a
// data-parallel run, in buckets, overlapping the backward pass. The
// parameters are taken in the order the backward pass finishes them (the last
// layer's first) and cut into buckets of at least `bucket_bytes` (a parameter
// larger than that is a bucket of its own; the last bucket takes the rest).
// After each layer's backward pass, layer_done() copies the gradients of every
// bucket whose layers are all done to the host and starts its sum
// (Communicator::start_sum), in bucket order on every rank; finish() waits
// for the sums and writes them back to the gradients.
//
// The buckets, their order and so the reduction are fixed by the model and
// `bucket_bytes` alone.

#include <cstddef>
#include <vector>

#include "nn/communicator.hpp"
#include "nn/layers/layer.hpp"

namespace patchseg::nn {

class GradientBuckets {
 public:
  // layer_parameters[i]: the parameters of layer i (forward order) whose
  // gradients are summed; empty for layers without them. The parameters and
  // the communicator must outlive the buckets.
  GradientBuckets(Communicator& communicator, std::vector<std::vector<Parameter*>> layer_parameters,
                  std::size_t bucket_bytes);

  // After the backward pass of `layer` (called for every layer, last to first).
  void layer_done(std::size_t layer);
  // After the whole backward pass: every gradient then holds the sum over the ranks.
  void finish();

  std::size_t bucket_count() const { return buckets_.size(); }
  std::size_t values() const { return values_; }  // floats summed per step
  // Seconds spent in finish() waiting for the sums, over all steps.
  double seconds_waiting() const { return seconds_waiting_; }

 private:
  struct Slot {
    Parameter* parameter;
    std::size_t offset;  // in the bucket's host copy
  };
  struct Bucket {
    std::vector<Slot> slots;
    std::size_t first_layer = 0;  // the earliest layer in it: the last one the backward pass finishes
    std::vector<float> host;
  };
  void start(Bucket& bucket);

  Communicator* communicator_;
  std::vector<Bucket> buckets_;
  std::size_t started_ = 0;  // buckets started this step, a prefix of buckets_
  std::size_t values_ = 0;
  double seconds_waiting_ = 0.0;
};

}  // namespace patchseg::nn
