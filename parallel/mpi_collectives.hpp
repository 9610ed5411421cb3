// Collectives over an MPI communicator (duplicated, so its messages never mix with others').
// Exact sums reduce the normalized ExactSum limbs with an integer MPI_SUM, which is exact and
// order-independent; max/min of doubles are exact by nature.
#pragma once
#include <mpi.h>

#include "core/interfaces.hpp"

namespace dem::par {

class MpiCollectives final : public core::Collectives {
 public:
  explicit MpiCollectives(MPI_Comm comm);
  ~MpiCollectives() override;
  MpiCollectives(const MpiCollectives&) = delete;
  MpiCollectives& operator=(const MpiCollectives&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  MPI_Comm comm() const { return comm_; }
  bool any(bool local) override;
  double max(double local) override;
  double min(double local) override;
  std::int64_t sum(std::int64_t local) override;
  std::uint64_t sum_wrapping(std::uint64_t local) override;
  std::vector<double> gather_all(std::span<const double> local) override;
  void sum_exact(std::span<core::ExactSum> sums) override;
  void throw_if_any(const core::FaultFlags& faults) override;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
};

}  // namespace dem::par
