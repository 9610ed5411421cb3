#!/usr/bin/env bash
# Time per body-step of dem for N = 10k .. 200k spheres in a dense bed (one rank). Prints a
# markdown table; the flat-cost claim holds if ns per body-step varies little with N.
# Usage: bench/scaling/cost_per_body.sh path/to/dem
set -euo pipefail
dem=${1:?usage: cost_per_body.sh path/to/dem}
here=$(cd "$(dirname "$0")" && pwd)
work=${WORK:-$here/../work/cost_per_body}
mkdir -p "$work"
echo "| N | steps | seconds | ns per body-step | neighbour rebuild, ns per body | pairs per body | peak RSS (MB) |"
echo "|---|---|---|---|---|---|---|"
# 20 layers; plan sides 23, 50, 100 spheres: 10.6k, 50k, 200k bodies, the same bed depth.
for n_side in 23 50 100; do
  side=$(python3 -c "print(($n_side - 0.5) * 0.017 + 2 * 0.0085)")
  height=$(python3 -c "print((20 - 0.5) * 0.017 + 2 * 0.0085)")
  out="$work/n$n_side"
  "$dem" run "$here/cost_per_body.toml" --out "$out" --quiet \
      --set "bodies.0.region.hi=[$side, $side, $height]" > "$out.log" 2>&1
  python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n = s["parameters"]["bodies"]
t = s["timed_seconds"]; k = s["timed_steps"]
final = s["stages"][-1]["final"]
rebuild = 1e9 * s["timers"]["rebuild"]["max"] / (s["neigh_builds"] * n)
print(f"| {n} | {k} | {t:.2f} | {1e9 * t / (n * k):.0f} | {rebuild:.0f} | "
      f"{s['neigh_pairs_per_particle']:.2f} | {s['peak_rss_kb'] / 1024:.0f} |")
PY
done
