#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and tests with. Idempotent: when every
# package is already installed it only checks (no apt-get update, no network).
# Usage: scripts/install_deps.sh [--peers] [--paraview] [--plots] [--slurm]
#   --peers     also the peer codes for the benchmarks (LAMMPS, LIGGGHTS, YADE)
#   --paraview  also ParaView (pvpython) for the snapshot reader test and the pictures
#   --plots     also matplotlib for the case plots (cases/*/plot_*.py, docs/tools/plot_*.py; the regression tests run them)
#   --slurm     also Slurm and munge for the job-chain test (cluster/test_chain.sh)
set -euo pipefail
packages=(build-essential cmake openmpi-bin libopenmpi-dev libeigen3-dev libhdf5-openmpi-dev
          hdf5-tools libmetis-dev catch2 libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
          libfmt-dev zlib1g-dev python3 python3-numpy python3-h5py time)
for arg in "$@"; do
  case "$arg" in
    --peers) packages+=(lammps liggghts yade) ;;
    --paraview) packages+=(paraview python3-paraview) ;;
    --plots) packages+=(python3-matplotlib) ;;
    --slurm) packages+=(slurm-wlm munge) ;;
    *) echo "install_deps.sh: unknown option '$arg' (allowed: --peers --paraview --plots --slurm)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps.sh: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install_deps.sh: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
