#!/usr/bin/python3
"""Regression check of the direct shear mini case (cases/direct_shear/mini_spheres.toml).

usage: check_direct_shear.py RUN_DIR

Physical checks that would fail if the sliding boxes, the servo on the shrinking area, the
stresses of eqs 5-6 or the fabric were wrong, and a band around the recorded peak friction angle.
"""
import json
import math
import sys

REFERENCE_PHI_PEAK = 39.5   # deg, mini_spheres.toml (one-sided boxes), recorded 2026-12-14
PHI_BAND = 4.0              # deg

from checks import check, finish  # noqa: E402 (tests/regression/checks.py)


s = json.load(open(f"{sys.argv[1]}/summary.json"))
r = s["report"]
check(r["kind"] == "direct_shear" and s["normal_stress_kPa"] == [25.0, 50.0, 75.0],
      "three boxes at 25, 50, 75 kPa, the lists at the top level of summary.json")
for box in r["boxes"]:
    sn = box["normal_stress_kPa"]
    check(abs(box["mean_measured_normal_stress_kPa"] / sn - 1.0) < 0.2,
          f"{sn:g} kPa box: the servo holds sigma_n on L (B - d) ({box['mean_measured_normal_stress_kPa']:.2f} kPa)")
    check(abs(box["max_slide_mm"] - 20.2) < 0.05, f"{sn:g} kPa box slid {box['max_slide_mm']:.3f} mm (20.2 planned)")
    # The mini's curves are stick-slip plateaus: their highest point fell at 10.6-11.8, 11.6-19.4
    # and 15.3-19.8 mm in three realizations (the same physics, summed in other orders). What
    # holds in all: no peak before 1 mm, and the stress mobilised within 5 mm (0.70-1.00).
    check(box["slide_at_peak_mm"] > 1.0, f"{sn:g} kPa box peaks at {box['slide_at_peak_mm']:.2f} mm")
    early = max(t for t, x in zip(box["curve_shear_stress_kPa"], box["curve_slide_mm"]) if x <= 5.0)
    check(early >= 0.6 * box["peak_shear_stress_kPa"],
          f"{sn:g} kPa box mobilised within 5 mm ({early / box['peak_shear_stress_kPa']:.2f} of its peak)")
    check(box["residual_shear_stress_kPa"] < box["peak_shear_stress_kPa"], f"{sn:g} kPa box softens after the peak")
    check(box["curve_shear_stress_kPa"][0] < 0.2 * box["peak_shear_stress_kPa"], "no shear stress before the slide")
    # The smoothed peak: the largest mean tau over a whole 1 mm window of slide, recomputed here.
    d, tau = box["curve_slide_mm"], box["curve_shear_stress_kPa"]
    w = r["peak_window_mm"]
    means = [sum(t for x, t in zip(d, tau) if end - w <= x <= end) / sum(1 for x in d if end - w <= x <= end)
             for end in d if end - w >= d[0]]
    check(math.isclose(box["peak_smoothed_shear_stress_kPa"], max(means), rel_tol=1e-9),
          f"{sn:g} kPa box: smoothed peak {box['peak_smoothed_shear_stress_kPa']:.2f} kPa is the largest "
          f"{w:g} mm window mean ({max(means):.2f})")
    check(0.8 * box["peak_shear_stress_kPa"] < box["peak_smoothed_shear_stress_kPa"] <= box["peak_shear_stress_kPa"],
          f"{sn:g} kPa box: smoothed peak within 20 % below the single-sample peak")
peaks = r["peak_shear_stress_kPa"]
check(peaks[0] < peaks[1] < peaks[2], f"peaks grow with sigma_n: {', '.join(f'{p:.1f}' for p in peaks)} kPa")
check(abs(r["phi_peak_deg"] - REFERENCE_PHI_PEAK) < PHI_BAND,
      f"phi_peak {r['phi_peak_deg']:.2f} deg within {PHI_BAND} of {REFERENCE_PHI_PEAK}")
check(r["phi_residual_deg"] < r["phi_peak_deg"], f"phi_residual {r['phi_residual_deg']:.2f} deg below the peak")
sig = r["normal_stress_at_peak_kPa"]
check(math.isclose(math.degrees(math.atan(sum(a * b for a, b in zip(sig, peaks)) / sum(a * a for a in sig))),
                   r["phi_peak_deg"]),
      "phi_peak is the least-squares angle through the origin of the peaks against sigma_n there")
# The proportional servo lags while the specimen dilates: a few kPa at this fast (0.1 m/s) rate.
check(all(abs(a - b) < 8.0 for a, b in zip(sig, r["normal_stress_kPa"])),
      f"sigma_n at the peaks {', '.join(f'{x:.1f}' for x in sig)} kPa within 8 kPa of the targets")
fab = s["fabric"]
check([f["at_mm"] for f in fab] == [0.0, 5.0, 20.0], "fabric at 0, 5 and 20 mm")
check(all(f["contacts"] > 50 for f in fab), f"fabric zones hold {[f['contacts'] for f in fab]} contacts")
check(fab[0]["a_t"] < 0.02 and fab[1]["a_t"] > 2 * fab[0]["a_t"],
      f"no tangential-force anisotropy before the shear (frictionless preparation): a_t {fab[0]['a_t']:.4f} -> {fab[1]['a_t']:.4f}")
check(fab[1]["a_n"] > fab[0]["a_n"], f"normal-force anisotropy grows with shear: {fab[0]['a_n']:.3f} -> {fab[1]['a_n']:.3f}")
check(abs(sum(e * (2 * math.pi / len(fab[0]["E"])) for e in fab[0]["E"]) - 1.0) < 1e-9, "E(theta) integrates to 1")
finish("direct_shear")
