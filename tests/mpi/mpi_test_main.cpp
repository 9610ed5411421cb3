#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "mpi_test_main.hpp"

__attribute__((weak)) void mpi_test_before_session() {}

int main(int argc, char** argv) {
  if (MPI_Init(&argc, &argv) != MPI_SUCCESS) return 1;
  int failed = 0;
  {
    mpi_test_before_session();
    Catch::Session session;
    failed = session.run(argc, argv);
  }
  int worst = 0;
  MPI_Allreduce(&failed, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
