#pragma once
// MpiCommunicator: nn::Communicator over MPI_COMM_WORLD (Open MPI or any
// MPI-3 library): all_gather is MPI_Allgatherv, sum MPI_Allreduce, start_sum MPI_Iallreduce (MPI_SUM,
// MPI_FLOAT), progress_sums MPI_Testall. Built only with PATCHSEG_MPI
// (library PatchSeg::nn_mpi).

#include <vector>

#include <mpi.h>

#include "nn/communicator.hpp"

namespace patchseg::nn {

class MpiCommunicator final : public Communicator {
 public:
  // Initialises MPI (funneled: only the main thread calls it) unless already
  // done; finalises it on destruction when it initialised it, unless an
  // exception is on its way out (see the destructor).
  MpiCommunicator(int* argc, char*** argv);
  ~MpiCommunicator() override;
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<float> all_gather(std::span<const float> local, std::span<const int> counts) override;
  void sum(std::span<double> values) override;
  void broadcast(std::span<float> values, int root) override;
  std::size_t start_sum(std::span<float> values) override;
  void progress_sums() override;
  void wait_sums() override;

 private:
  bool initialised_here_ = false;
  int rank_ = 0;
  int size_ = 1;
  std::vector<MPI_Request> pending_;
};

}  // namespace patchseg::nn
