#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds, and runs the whole test suite (unit, MPI,
# regression, verification, equivalence, the Slurm job chain) through ctest. This is what CI
# runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh --paraview --slurm --plots  # matplotlib: the cases' plots run in the regression tests
scripts/build.sh
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_rmaps_base_oversubscribe=true OMPI_MCA_mpi_yield_when_idle=1
# PMIx security by user id, not munge: with munge installed (--slurm) but munged not running,
# every mpirun would retry munge for 2.3 s (cases/main.cpp does the same for singletons).
export PMIX_MCA_psec=native
cd build
ctest --output-on-failure -j2 "$@"
