#!/bin/bash
# Measures the item costs the rebalance weighs (core/work_model.hpp): runs CONFIG (default: the
# shipped footing, clumps on a geogrid) on one rank and prints bench/balance/costs.py's table.
#   bash bench/balance/calibrate.sh [CONFIG [dem run arguments...]]
# Run nothing else on the machine meanwhile. Env: DEM_BIN (default build/dem), OUT (default
# bench/work/balance/calibrate).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
config=${1:-cases/footing/default.toml}
shift || true
dem=${DEM_BIN:-build/dem}
out=${OUT:-bench/work/balance/calibrate}
rm -rf "$out"
mkdir -p "$(dirname "$out")"
"$dem" run "$config" --out "$out" "$@" > "$out.log" 2>&1 || { tail -n 20 "$out.log" >&2; exit 1; }
/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); print(f"{sys.argv[2]} on 1 rank: {s["steps"]} steps, {s["wall_seconds"]:.1f} s")' "$out/summary.json" "$config"
/usr/bin/python3 bench/balance/costs.py "$out/summary.json"
