// Shared pieces of the MPI test programs (DESIGN.md "Tests, in layers"): rank helpers, and a
// main (mpi_test_main.cpp) that runs the Catch2 session between MPI_Init and MPI_Finalize and
// reduces the failure count so every rank exits with the same code. A program that needs work
// before the session (e.g. a clean output folder) defines mpi_test_before_session().
#pragma once
#include <mpi.h>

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

}  // namespace dem::testing

// Called collectively after MPI_Init, before the tests; the default does nothing.
void mpi_test_before_session();
