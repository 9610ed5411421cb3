#!/usr/bin/python3
"""cases/footing/bearing_capacity.py against the textbook tables of the bearing capacity factors
(Das, Principles of Foundation Engineering, table 3.4: N_q, Vesic's N_gamma; Meyerhof's N_gamma
from the same formula's table) and a hand computation of q_ult; bad inputs exit non-zero."""
import json
import os
import subprocess
import sys

script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "footing",
                      "bearing_capacity.py")
TABLE = {  # phi: (N_q, N_gamma Vesic, N_gamma Meyerhof)
    30: (18.40, 22.40, 15.67), 35: (33.30, 48.03, 37.15), 40: (64.20, 109.41, 93.69),
    45: (134.87, 271.76, 262.74)}


def run(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


fails = []
for phi, (nq, ngv, ngm) in TABLE.items():
    r = run("--phi-deg", str(phi), "--gamma-kN-m3", "18", "--width-m", "0.152", "--json")
    out = json.loads(r.stdout)
    for key, want in (("N_q", nq), ("N_gamma_vesic", ngv), ("N_gamma_meyerhof", ngm)):
        if abs(out[key] - want) > 1e-4 * want + 0.005:  # the tables round to 0.01
            fails.append(f"phi {phi}: {key} {out[key]:.3f}, table {want}")
    q = 0.4 * 18 * 0.152 * out["N_gamma_vesic"]
    if abs(out["q_ult_kPa_vesic"] - q) > 1e-9 * q:
        fails.append(f"phi {phi}: q_ult {out['q_ult_kPa_vesic']} != 0.4 gamma B N_gamma = {q}")
# gamma from porosity: (1 - 0.4) 2650 kg/m3 g = 15.598 kN/m3
out = json.loads(run("--phi-deg", "35", "--gamma-from-porosity", "0.4", "--width-m", "1",
                     "--json").stdout)
if abs(out["gamma_kN_m3"] - 0.6 * 2650 * 9.81 / 1e3) > 1e-9:
    fails.append(f"gamma from porosity {out['gamma_kN_m3']}")
for bad in (["--phi-deg", "75", "--gamma-kN-m3", "18", "--width-m", "1"],
            ["--phi-deg", "35", "--width-m", "1"],
            ["--phi-deg", "35", "--gamma-from-porosity", "1.2", "--width-m", "1"]):
    r = run(*bad)
    if r.returncode == 0 or "bearing_capacity.py" not in r.stderr + r.stdout:
        fails.append(f"{' '.join(bad)}: exit {r.returncode}, expected an error naming the tool")
print("\n".join(fails) if fails else "bearing capacity factors match the tables")
sys.exit(1 if fails else 0)
