#include "nn/mpi_communicator.hpp"

#include <exception>
#include <limits>
#include <string>

#include "host/core/error.hpp"

namespace patchseg::nn {

namespace {

// MPI counts are int: larger messages would need derived datatypes, and no
// tensor of the trainer comes near 2^31 elements.
int mpi_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw Error("MPI: a message of " + std::to_string(n) + " values exceeds MPI's int count");
  }
  return static_cast<int>(n);
}

}  // namespace

MpiCommunicator::MpiCommunicator(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    initialised_here_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiCommunicator::~MpiCommunicator() {
  // Leaving with an error: MPI_Finalize would wait for ranks that may be
  // waiting in a collective for this one. mpirun ends them instead when this
  // process exits with its error's code.
  if (!initialised_here_ || std::uncaught_exceptions() > 0) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

std::vector<float> MpiCommunicator::all_gather(std::span<const float> local, std::span<const int> counts) {
  if (counts.size() != static_cast<std::size_t>(size_) || counts[rank_] != mpi_count(local.size())) {
    throw Error("MPI: all_gather of " + std::to_string(local.size()) + " values disagrees with its counts");
  }
  std::vector<int> offsets(size_);
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[r] = mpi_count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<float> all(total);
  MPI_Allgatherv(local.data(), counts[rank_], MPI_FLOAT, all.data(), counts.data(), offsets.data(), MPI_FLOAT,
                 MPI_COMM_WORLD);
  return all;
}

void MpiCommunicator::sum(std::span<double> values) {
  MPI_Allreduce(MPI_IN_PLACE, values.data(), mpi_count(values.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

void MpiCommunicator::broadcast(std::span<float> values, int root) {
  MPI_Bcast(values.data(), mpi_count(values.size()), MPI_FLOAT, root, MPI_COMM_WORLD);
}

std::size_t MpiCommunicator::start_sum(std::span<float> values) {
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Iallreduce(MPI_IN_PLACE, values.data(), mpi_count(values.size()), MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD, &request);
  pending_.push_back(request);
  return pending_.size() - 1;
}

void MpiCommunicator::progress_sums() {
  if (pending_.empty()) return;
  int all_done = 0;
  MPI_Testall(static_cast<int>(pending_.size()), pending_.data(), &all_done, MPI_STATUSES_IGNORE);
}

void MpiCommunicator::wait_sums() {
  MPI_Waitall(static_cast<int>(pending_.size()), pending_.data(), MPI_STATUSES_IGNORE);
  pending_.clear();
}

}  // namespace patchseg::nn
