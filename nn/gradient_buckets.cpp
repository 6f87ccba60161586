#include "nn/gradient_buckets.hpp"

#include <chrono>

#include "host/core/error.hpp"

namespace patchseg::nn {

GradientBuckets::GradientBuckets(Communicator& communicator, std::vector<std::vector<Parameter*>> layer_parameters,
                                 std::size_t bucket_bytes)
    : communicator_(&communicator) {
  if (bucket_bytes == 0) throw Error("gradient buckets: bucket_bytes must be positive");
  Bucket current;
  for (std::size_t layer = layer_parameters.size(); layer-- > 0;) {
    for (Parameter* p : layer_parameters[layer]) {
      current.slots.push_back({p, current.host.size()});
      current.host.resize(current.host.size() + p->grad.size());
      current.first_layer = layer;
      if (current.host.size() * sizeof(float) >= bucket_bytes) {
        values_ += current.host.size();
        buckets_.push_back(std::move(current));
        current = Bucket{};
      }
    }
  }
  if (!current.slots.empty()) {
    values_ += current.host.size();
    buckets_.push_back(std::move(current));
  }
}

void GradientBuckets::start(Bucket& bucket) {
  for (const Slot& s : bucket.slots)
    s.parameter->grad.buffer().read(bucket.host.data() + s.offset, s.parameter->grad.size());
  communicator_->start_sum(bucket.host);
}

void GradientBuckets::layer_done(std::size_t layer) {
  while (started_ < buckets_.size() && buckets_[started_].first_layer >= layer) start(buckets_[started_++]);
  communicator_->progress_sums();
}

void GradientBuckets::finish() {
  while (started_ < buckets_.size()) start(buckets_[started_++]);
  const auto t0 = std::chrono::steady_clock::now();
  communicator_->wait_sums();
  seconds_waiting_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (Bucket& b : buckets_)
    for (const Slot& s : b.slots) s.parameter->grad.buffer().write(b.host.data() + s.offset, s.parameter->grad.size());
  started_ = 0;
}

}  // namespace patchseg::nn
