#!/usr/bin/env bash
# The same run twice gives the same state_hash and the same results in summary.json
# (everything but the timings). Usage: check_same_run.sh DEM CASE.toml [--set ...]
set -euo pipefail
dem=$1; config=$2; shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for k in 1 2; do "$dem" run "$config" --out "$work/run$k" --quiet "$@" > "$work/log$k" 2>&1 || { cat "$work/log$k"; exit 1; }; done
python3 - "$work/run1/summary.json" "$work/run2/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
def strip(s):
    s = dict(s)
    for k in ("wall_seconds", "timers", "peak_rss_kb", "timed_seconds", "bodies_steps_per_second"):
        s.pop(k, None)
    s["stages"] = [{k: v for k, v in st.items() if k != "wall_seconds"} for st in s["stages"]]
    return s
print("state_hash", a["state_hash"], b["state_hash"])
if a["state_hash"] != b["state_hash"]:
    sys.exit("FAIL: state_hash differs between two identical runs")
if strip(a) != strip(b):
    sys.exit("FAIL: results in summary.json differ between two identical runs")
if a["steps"] < 100:
    sys.exit("FAIL: the run made fewer than 100 steps; the check would be empty")
PY
cmp "$work/run1/series.csv" "$work/run2/series.csv" || { echo "FAIL: series.csv differs"; exit 1; }
echo "same run twice: identical"
