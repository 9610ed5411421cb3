#!/bin/bash
# What the machine gives two busy processes, without any DEM code: bench/scaling/stall_probe.cpp
# spins SECONDS (default 20) alone, then as two copies at once (unbound), and each prints the time
# it did not run (gaps > 2 ms). Run it with nothing else busy (pause production runs first).
#   bash bench/scaling/stall_probe.sh [SECONDS]
set -eu
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
WORK="${WORK:-$ROOT/bench/work}"
mkdir -p "$WORK"
seconds=${1:-20}
exe="$WORK/stall_probe"
c++ -O2 -std=c++20 -o "$exe" "$ROOT/bench/scaling/stall_probe.cpp"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cpus"
"$exe" "$seconds" alone
"$exe" "$seconds" copy_a & "$exe" "$seconds" copy_b
wait
