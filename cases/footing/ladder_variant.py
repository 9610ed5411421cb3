#!/usr/bin/python3
"""Writes a variant of a held-load footing config (make_case.py ladder_kPa) for the quasi-static
checks of REPORT.md: the ladder cut after a load, and optionally a material's density scaling
(`mass_scale`) changed in every load stage, so that one end-of-approach checkpoint can be loaded
with two scalings (docs/CONFIG.md, stage `materials`).

usage: ladder_variant.py IN.toml OUT.toml [--last-kPa P] [--mass-scale MATERIAL=S]
The rest of IN.toml is kept as it is; a restart from a checkpoint of IN then needs
`--allow-config-change` and IN's case name (`--set 'case.name="..."'`).
"""
import argparse
import os
import re
import sys
import tomllib

LOAD = re.compile(r'^name = "load_([0-9.]+)kPa"')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("config")
    ap.add_argument("out")
    ap.add_argument("--last-kPa", type=float, help="drop the load stages above this load")
    ap.add_argument("--mass-scale", metavar="MATERIAL=S", help="this material's mass_scale in every load stage")
    a = ap.parse_args()
    text = open(a.config).read()
    materials = [m["name"] for m in tomllib.loads(text).get("materials", [])]
    scale = None
    if a.mass_scale:
        name, _, value = a.mass_scale.partition("=")
        if name not in materials:
            sys.exit(f"ladder_variant.py: --mass-scale: no material '{name}' in {a.config} (it has {', '.join(materials)})")
        try:
            scale = (name, float(value))
        except ValueError:
            sys.exit(f"ladder_variant.py: --mass-scale: '{value}' is not a number (expected MATERIAL=S)")
    # Split into the head, the [[stages]] blocks and the tail ([report], [output], ...).
    lines = text.splitlines(keepends=True)
    starts = [i for i, l in enumerate(lines) if l.startswith("[[stages]]")]
    if not starts:
        sys.exit(f"ladder_variant.py: {a.config} has no [[stages]]")
    tail_at = next((i for i in range(starts[-1] + 1, len(lines))
                    if lines[i].startswith("[") and not lines[i].startswith("[stages.")), len(lines))
    head, tail = lines[:starts[0]], lines[tail_at:]
    blocks = [lines[s:e] for s, e in zip(starts, starts[1:] + [tail_at])]
    out, loads = [], 0
    for block in blocks:
        m = next(filter(None, map(LOAD.match, block)), None)
        if m and a.last_kPa is not None and float(m.group(1)) > a.last_kPa + 1e-9:
            continue
        if m:
            loads += 1
            if scale:
                while block and not block[-1].strip():
                    block = block[:-1]
                block = block + [f"[stages.materials.{scale[0]}]\n", f"mass_scale = {scale[1]:g}\n", "\n"]
        out += block
    if loads == 0:
        sys.exit(f"ladder_variant.py: no load stage of {a.config} is kept (names load_<P>kPa)")
    variant = "".join(head + out + tail)
    try:  # the variant must still parse (a load stage with its own [stages.materials.X] would not)
        tomllib.loads(variant)
    except tomllib.TOMLDecodeError as e:
        sys.exit(f"ladder_variant.py: the variant of {a.config} is not valid TOML ({e}); nothing written")
    with open(a.out + ".part", "w") as f:
        f.write(variant)
    os.replace(a.out + ".part", a.out)
    print(f"ladder_variant.py: {a.out}: {loads} load stage(s)" + (f", {scale[0]} mass_scale {scale[1]:g} in each" if scale else ""))


if __name__ == "__main__":
    main()
