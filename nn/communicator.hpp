#pragma once
// Communicator: the collectives data-parallel training needs between the
// processes (ranks) of one run, each with its own device and model replica.
// The trainer, the batch norm and the gradient buckets see only this
// interface; nn/mpi_communicator.hpp implements it over MPI, in a library of
// its own, so that nn builds without MPI.
//
// Every rank calls the same collectives in the same order (the ranks of a run
// take the same number of steps). Sums are in float or double with the
// reduction order of the implementation: fixed for a given rank count and
// message size, so a run repeats bit for bit at the same rank count.

#include <cstddef>
#include <span>
#include <vector>

namespace patchseg::nn {

class Communicator {
 public:
  virtual ~Communicator() = default;

  virtual int rank() const = 0;  // 0 .. size() - 1
  virtual int size() const = 0;

  // Every rank's `local`, concatenated in rank order, on every rank; rank r's
  // holds counts[r] values (the same counts on every rank).
  virtual std::vector<float> all_gather(std::span<const float> local, std::span<const int> counts) = 0;
  // Sums `values` over the ranks in place, on every rank (blocking).
  virtual void sum(std::span<double> values) = 0;
  // Rank `root`'s `values` on every rank (same length on every rank).
  virtual void broadcast(std::span<float> values, int root) = 0;

  // Starts summing `values` over the ranks in place and returns at once; the
  // memory must stay untouched until wait_sums(). Returns the sum's index
  // (0, 1, ... since the last wait_sums()).
  virtual std::size_t start_sum(std::span<float> values) = 0;
  // Lets the started sums advance (called between pieces of computation, so
  // that communication overlaps it without a thread of its own).
  virtual void progress_sums() = 0;
  // Waits for every started sum; their values are then the totals.
  virtual void wait_sums() = 0;
};

}  // namespace patchseg::nn
