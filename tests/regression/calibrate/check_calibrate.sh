#!/usr/bin/env bash
# cases/calibration/calibrate.py against fake_dem.py, a model with known answers: it must meet
# both targets within its tolerances, report the values that meet them and every run, exit 0;
# unreachable targets must exit 3 with met = false; bad arguments must exit 2.
set -eu
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cal=("/usr/bin/python3" "$ROOT/cases/calibration/calibrate.py" --dem "$HERE/fake_dem.py"
     --triaxial "$ROOT/cases/triaxial/mini.toml" --shear "$ROOT/cases/direct_shear/mini_spheres.toml")
chmod +x "$HERE/fake_dem.py"
"${cal[@]}" --target-modulus-MPa 120 --target-phi-peak-deg 36 --out "$work/a"
/usr/bin/python3 - "$work/a/calibration.json" <<'PY'
import json, math, sys
c = json.load(open(sys.argv[1]))
e = 0.26 * c["emod"] / 1e6 * (1 + 0.02 * math.sin(c["emod"] / 1e8))
phi = math.degrees(math.atan(0.45 + 0.6 * c["friction"] / (1 + c["friction"])))
assert abs(e / 120 - 1) < 0.03, e
assert abs(phi - 36) < 1.0, phi
assert abs(c["elastic_modulus_MPa"] - e) < 1e-9 and abs(c["phi_peak_deg"] - phi) < 1e-9
assert c["met"] == {"elastic_modulus": True, "phi_peak": True}
assert len(c["runs"]) <= 8, len(c["runs"])
print(f"ok: E* = {c['emod'] / 1e6:.1f} MPa (E = {e:.2f}), mu = {c['friction']:.4f} (phi = {phi:.2f}) in {len(c['runs'])} runs")
PY
set +e
"${cal[@]}" --target-modulus-MPa 120 --target-phi-peak-deg 70 --out "$work/b" --max-runs 4
code=$?
[[ $code -eq 3 ]] || { echo "FAIL: unreachable phi gave exit $code, not 3"; exit 1; }
grep -q '"phi_peak": false' "$work/b/calibration.json" || { echo "FAIL: met.phi_peak not false"; exit 1; }
"${cal[@]}" --target-modulus-MPa -5 --target-phi-peak-deg 40 --out "$work/c" 2> "$work/err"
code=$?
[[ $code -eq 2 ]] && grep -q "must be positive" "$work/err" || { echo "FAIL: bad target gave exit $code"; exit 1; }
echo "ok: unreachable target exits 3, bad arguments exit 2"
