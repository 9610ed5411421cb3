#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds, and runs the shipped small default case: a quarter
# footing box filled layer by layer with crushed-limestone clumps over one geogrid sheet, the
# footing pushed in (cases/footing/default.toml, ~3-5 min on 2 cores), into out/footing_default,
# then plots its load-settlement curve and the sheet's displacement (out/footing_default/plot_*.png).
# Extra arguments go to `dem run`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh --plots
scripts/build.sh
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_mpi_yield_when_idle=1
mpirun -np 2 build/dem run cases/footing/default.toml --out out/footing_default "$@"
/usr/bin/python3 cases/footing/plot_footing.py out/footing_default/plot out/footing_default
