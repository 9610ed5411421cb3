#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds, and runs the shipped small default case
# (cases/settling_bed/mini.toml) into out/settling_bed. Extra arguments go to `dem run`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
mpirun -np 1 build/dem run cases/settling_bed/mini.toml --out out/settling_bed "$@"
