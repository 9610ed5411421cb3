#!/usr/bin/python3
"""Item costs of a run (core/work_model.hpp) from its summary.json: each stage's seconds, summed
over ranks, over the items it works on, summed over steps (summary.json work_items):
  body   = integrate / body_steps                      (Euler's equations, the leapfrog)
  pebble = (pebbles + gather + wall_forces) / pebble_steps
  pair   = pair_forces / pair_steps                    (candidate pairs, touching or not)
  bond   = bond_forces / bond_steps
Prints them in ns and as [decomposition] keys. Usage: costs.py SUMMARY.json [...] (several runs:
their seconds and items are added)."""
import json
import sys

STAGES = {"body": ["integrate"], "pebble": ["pebbles", "gather", "wall_forces"],
          "pair": ["pair_forces"], "bond": ["bond_forces"]}

if len(sys.argv) < 2:
    sys.exit(__doc__)
seconds = {k: 0.0 for k in STAGES}
items = {k: 0 for k in STAGES}
for path in sys.argv[1:]:
    try:
        s = json.load(open(path))
        timers, work, ranks = s["timers"], s["work_items"], s["ranks"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"costs.py: {path}: not a run summary with timers and work_items ({e})")
    for k, stages in STAGES.items():
        seconds[k] += sum(timers[t]["avg"] * ranks for t in stages if t in timers)
        items[k] += work[f"{k}_steps"]
print("item    seconds       item-steps   ns per item-step")
costs = {}
for k in STAGES:
    costs[k] = 1e9 * seconds[k] / items[k] if items[k] > 0 else 0.0
    print(f"{k:7s} {seconds[k]:10.2f}  {items[k]:15d}  {costs[k]:10.1f}")
print("\n[decomposition]")
for k in STAGES:
    print(f"cost_{k} = {max(0, round(costs[k]))}")
