#!/usr/bin/python3
"""Checks a maintained-load footing run (cases/footing/ladder_check.toml; make_case.py
ladder_stages): each load held by the servo until the footing is at rest, the run ended by the first
load the footing plunged under (end_run_on), the report's held points and capacity bracket, and
a restart from the checkpoint written as the run ended, which must run nothing more.

usage: check_ladder.py RUN_DIR [RESTARTED_RUN_DIR [OTHER_RANKS_RUN_DIR]]
"""
import json
import os
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "..", "cases", "footing", "ladder_check.toml")


def main():
    run = sys.argv[1]
    s = json.load(open(os.path.join(run, "summary.json")))
    cfg = tomllib.load(open(CONFIG, "rb"))
    stages = {st["name"]: st for st in cfg["stages"]}
    ladder = [st["name"] for st in cfg["stages"] if "servo" in st.get("walls", {}).get("footing", {})]
    r = s["report"]
    state, target = r["held_state"], r["held_target_MPa"]
    ran = [st["name"] for st in s["stages"]]
    held = [n for n in ladder if n in ran]
    check(len(state) == len(held) == len(target) >= 2, f"one held point per load run ({len(held)})")
    check(state[-1] == "plunged" and "plunged" not in state[:-1],
          f"the run ends at the first plunge: {state}")
    check(s["stages"][-1]["end_reason"] == "stop_wall_travel", "the last stage ended on its travel")
    check(s["stages_not_run"] == ladder[len(held):] and len(s["stages_not_run"]) > 0,
          f"the loads after the plunge are not run: {s['stages_not_run']}")
    settled = [t for t, st in zip(target, state) if st == "settled"]
    check(r["max_settled_MPa"] == max(settled), f"max_settled_MPa {r['max_settled_MPa']} = {max(settled)}")
    check(r["capacity_bracket_MPa"] == [target[-2], target[-1]],
          f"capacity bracket {r['capacity_bracket_MPa']} = the last held and the plunge load")
    for k, name in enumerate(held):
        st, res = stages[name], s["stages"][ran.index(name)]
        want = st["walls"]["footing"]["servo"]["stress_kPa"] / 1e3
        check(abs(target[k] - want) < 1e-12, f"{name}: target {target[k]} MPa from the config")
        if state[k] == "settled":
            rest = "stop_wall_rest" if "stop_wall_rest" in st else "stop_speed"
            check(res["end_reason"] == rest, f"{name}: settled, ended on {res['end_reason']} ({rest})")
            if rest == "stop_speed":
                check(res["final"]["rms_speed"] <= st["stop_speed"],
                      f"{name}: rms {res['final']['rms_speed']:.3g} <= {st['stop_speed']}")
            check(abs(r["held_pressure_MPa"][k] - want) <= 0.02 * want,
                  f"{name}: the servo holds {r['held_pressure_MPa'][k]:.5f} MPa within 2%")
            if rest == "stop_wall_rest":  # the rate over the last window: below D/T (rows 1 ms apart)
                w = st["stop_wall_rest"]
                limit = 1e3 * w["distance"] / w["time"]
                check(0.0 <= r["held_rate_mm_s"][k] < 1.2 * limit,
                      f"{name}: at rest, rate {r['held_rate_mm_s'][k]:.4f} mm/s < {limit:.3f} mm/s")
        elif state[k] == "plunged" and "stop_wall_rest" in st:
            w = st["stop_wall_rest"]
            check(r["held_rate_mm_s"][k] > 1e3 * w["distance"] / w["time"],
                  f"{name}: plunging at {r['held_rate_mm_s'][k]:.3f} mm/s, faster than the rest rate")
    stop = stages[held[-1]]["stop_wall_travel"]
    # The travel counts from the start of its `since` stage (the first load, where the footing has
    # just touched; the settlement counts from the first series row in it, up to 0.1 mm later)
    # or of the plunge's own stage.
    base = 0.0 if stop.get("since") == held[0] else r["held_settlement_mm"][-2]
    travel, limit = r["held_settlement_mm"][-1] - base, 1e3 * stop["distance"]
    check(limit - 0.1 <= travel < limit + 0.5, f"the travel {travel:.3f} mm since {stop.get('since', held[-1])} "
          f">= {limit:.3f} mm")
    check(r["held_settlement_mm"][-2] < limit or "since" not in stop,
          "the settlement limit was not passed before the last load")
    check(all(b >= a - 0.05 for a, b in zip(r["held_settlement_mm"], r["held_settlement_mm"][1:])),
          f"settlement grows with the load: {r['held_settlement_mm']}")
    for other in sys.argv[2:]:
        o = json.load(open(os.path.join(other, "summary.json")))
        check(o["state_hash"] == s["state_hash"] and o["report"]["held_state"] == state and
              o["stages_not_run"] == s["stages_not_run"],
              f"{other}: the same run (state_hash {o['state_hash']}, {o['ranks']} rank(s), "
              f"{o['jobs']} job(s))")
    finish("maintained-load")


if __name__ == "__main__":
    main()
