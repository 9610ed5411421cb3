#!/usr/bin/python3
"""Checks dem checkpoints with h5py (Debian python3-h5py; run with /usr/bin/python3).

  verify_checkpoints.py BODIES A.h5 [B.h5 ...]

A.h5: every dataset is read in full; the root attribute complete = 1; /bodies/gid has BODIES rows,
strictly increasing (1..BODIES); every /bodies dataset has BODIES rows. Every further file must
hold the same datasets as A.h5 with identical contents (numpy.array_equal, dtype and shape
included) and the same root attributes except `ranks` (the writer's rank count, different by
design). /bodies, /contacts and /pebble_reference are the groups the brief names; the other
groups are compared too and reported on their own line. Prints one line per check, 'PASS' or
'FAIL', and exits 1 on any failure.
"""
import sys

import h5py
import numpy as np

KEY_GROUPS = ("bodies", "contacts", "pebble_reference")


def datasets(f):
    out = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj) if isinstance(obj, h5py.Dataset) else None)
    return out


def main():
    bodies = int(sys.argv[1])
    files = sys.argv[2:]
    ok = True

    def report(good, text):
        nonlocal ok
        ok &= bool(good)
        print(("PASS " if good else "FAIL ") + text)

    ref = h5py.File(files[0], "r")
    ref_sets = datasets(ref)
    ref_data = {name: d[()] for name, d in ref_sets.items()}  # reads every dataset back in full
    nbytes = sum(a.nbytes for a in ref_data.values())
    report(True, f"{files[0]}: {len(ref_data)} datasets read back, {nbytes / 1e6:.1f} MB of data")
    report(ref.attrs.get("complete") == 1, f"{files[0]}: root attribute complete = {ref.attrs.get('complete')}")
    gid = ref_data["bodies/gid"]
    report(gid.shape == (bodies,), f"/bodies/gid has {gid.shape[0]} rows (expected {bodies})")
    report(bool(np.all(np.diff(gid) > 0)), "/bodies/gid strictly increasing (sorted, no duplicates)")
    report(gid[0] == 1 and gid[-1] == bodies, f"/bodies/gid runs {gid[0]}..{gid[-1]}")
    rows = {n: a.shape[0] for n, a in ref_data.items() if n.startswith("bodies/")}
    report(all(r == bodies for r in rows.values()), f"all {len(rows)} /bodies datasets have {bodies} rows")
    for g in ("contacts", "pebble_reference", "wall_contacts"):
        n = next((a.shape[0] for k, a in ref_data.items() if k.startswith(g + "/")), 0)
        print(f"INFO /{g}: {n} rows")
    c1, c2 = ref_data["contacts/key1"], ref_data["contacts/key2"]
    order = np.lexsort((c2, c1))
    report(bool(np.all(order == np.arange(len(c1)))), "/contacts sorted by (key1, key2)")

    for other in files[1:]:
        f = h5py.File(other, "r")
        sets = datasets(f)
        report(set(sets) == set(ref_sets), f"{other}: same {len(sets)} dataset names as {files[0]}")
        by_group = {}
        for name in sorted(set(sets) & set(ref_sets)):
            a, b = ref_data[name], sets[name][()]
            same = a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)
            g = name.split("/")[0]
            by_group.setdefault(g, []).append((name, same))
        for g in KEY_GROUPS:
            items = by_group.get(g, [])
            bad = [n for n, s in items if not s]
            report(items and not bad, f"{other}: /{g}: {len(items)} datasets identical"
                   + (f"; differ: {bad}" if bad else ""))
        for g in sorted(set(by_group) - set(KEY_GROUPS)):
            bad = [n for n, s in by_group[g] if not s]
            report(not bad, f"{other}: /{g}: {len(by_group[g])} datasets identical"
                   + (f"; differ: {bad}" if bad else ""))
        diff = []
        for k in sorted(set(ref.attrs) | set(f.attrs)):
            if k == "ranks":
                continue
            if k not in ref.attrs or k not in f.attrs or not np.array_equal(ref.attrs[k], f.attrs[k]):
                diff.append(k)
        report(not diff, f"{other}: root attributes equal except ranks ({int(ref.attrs['ranks'])} vs "
               f"{int(f.attrs['ranks'])})" + (f"; differ: {diff}" if diff else ""))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
