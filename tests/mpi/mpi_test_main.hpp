// Shared pieces of the MPI test programs (DESIGN.md "Tests, in layers"): rank helpers, and a
// main (mpi_test_main.cpp) that runs the Catch2 session between MPI_Init and MPI_Finalize and
// reduces the failure count so every rank exits with the same code. A program that needs work
// before the session (e.g. a clean output folder) defines mpi_test_before_session().
#pragma once
#include <mpi.h>

#include <vector>

namespace dem::testing {

inline int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

inline int world_size() {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// Collective: whether every rank holds the same vector (elementwise min == max over ranks).
inline bool same_on_every_rank(const std::vector<int>& values) {
  int count = static_cast<int>(values.size()), low_count = 0, high_count = 0;
  MPI_Allreduce(&count, &low_count, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&count, &high_count, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (low_count != high_count) return false;
  std::vector<int> low(values.size()), high(values.size());
  MPI_Allreduce(values.data(), low.data(), count, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(values.data(), high.data(), count, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return low == values && high == values;
}

}  // namespace dem::testing

// Called collectively after MPI_Init, before the tests; the default does nothing.
void mpi_test_before_session();
