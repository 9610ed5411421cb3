#include "parallel/mpi_collectives.hpp"

#include <vector>

#include "parallel/mpi_check.hpp"

namespace dem::par {

MpiCollectives::MpiCollectives(MPI_Comm comm) {
  check_mpi(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  check_mpi(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check_mpi(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

MpiCollectives::~MpiCollectives() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

bool MpiCollectives::any(bool local) {
  int in = local ? 1 : 0, out = 0;
  check_mpi(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm_), "MPI_Allreduce(any)");
  return out != 0;
}

double MpiCollectives::max(double local) {
  double out = 0.0;
  check_mpi(MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce(max)");
  return out;
}

double MpiCollectives::min(double local) {
  double out = 0.0;
  check_mpi(MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_MIN, comm_), "MPI_Allreduce(min)");
  return out;
}

std::int64_t MpiCollectives::sum(std::int64_t local) {
  std::int64_t out = 0;
  check_mpi(MPI_Allreduce(&local, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "MPI_Allreduce(sum)");
  return out;
}

std::uint64_t MpiCollectives::sum_wrapping(std::uint64_t local) {
  std::uint64_t out = 0;
  check_mpi(MPI_Allreduce(&local, &out, 1, MPI_UINT64_T, MPI_SUM, comm_), "MPI_Allreduce(hash)");
  return out;
}

std::vector<double> MpiCollectives::gather_all(std::span<const double> local) {
  const int mine = static_cast<int>(local.size());
  std::vector<int> counts(size_), offsets(size_, 0);
  check_mpi(MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_),
            "MPI_Allgather(counts)");
  for (int r = 1; r < size_; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> out(static_cast<std::size_t>(offsets.back() + counts.back()));
  check_mpi(MPI_Allgatherv(local.data(), mine, MPI_DOUBLE, out.data(), counts.data(),
                           offsets.data(), MPI_DOUBLE, comm_),
            "MPI_Allgatherv(values)");
  return out;
}

void MpiCollectives::sum_exact(std::span<core::ExactSum> sums) {
  if (size_ == 1 || sums.empty()) return;
  constexpr int n = core::ExactSum::kLimbs;
  std::vector<std::int64_t> buffer(sums.size() * n);
  for (std::size_t k = 0; k < sums.size(); ++k) {
    sums[k].normalize();
    const std::int64_t* limbs = std::as_const(sums[k]).limbs();
    std::copy(limbs, limbs + n, buffer.begin() + k * n);
  }
  check_mpi(MPI_Allreduce(MPI_IN_PLACE, buffer.data(), static_cast<int>(buffer.size()),
                          MPI_INT64_T, MPI_SUM, comm_),
            "MPI_Allreduce(exact sum)");
  for (std::size_t k = 0; k < sums.size(); ++k)
    std::copy(buffer.begin() + k * n, buffer.begin() + (k + 1) * n, sums[k].limbs());
}

void MpiCollectives::throw_if_any(const core::FaultFlags& faults) {
  // The lowest rank with a fault sends its message to everyone.
  const int mine = faults.raised() ? rank_ : size_;
  int first = size_;
  check_mpi(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce(faults)");
  if (first == size_) return;
  std::string message = faults.message();
  int length = static_cast<int>(message.size());
  check_mpi(MPI_Bcast(&length, 1, MPI_INT, first, comm_), "MPI_Bcast(fault length)");
  message.resize(length);
  check_mpi(MPI_Bcast(message.data(), length, MPI_CHAR, first, comm_), "MPI_Bcast(fault)");
  throw core::RuntimeFault(core::str("rank ", first, ": ", message));
}

}  // namespace dem::par
