"""Tables of bench/checkpoint/run_checkpoint_bench.sh, and its strace phase splits.

    python3 summarize_checkpoint.py summary results_DATE.csv [diagnostics_DATE.txt [verify_DATE.txt]]
    python3 summarize_checkpoint.py strace-write FILE.strace      (key=value lines)
    python3 summarize_checkpoint.py strace-read FILE.strace NAME.h5

MB = 1e6 bytes (as dem and dd print them). Medians over the repetitions, min-max beside them.
write / dd: dem's write MB/s over the median dd write MB/s (dd conv=fsync, same folder, same run);
the target is >= 0.5.
"""
import csv
import os
import re
import statistics
import sys
from collections import defaultdict

LINE = re.compile(r"^(?:(\d+)\s+)?(\d\d):(\d\d):(\d\d\.\d+)\s+(\w+)\((.*)\)\s+=\s+(-?\d+).*<([\d.]+)>$")


def parse_strace(path):
    out = []
    for line in open(path):
        m = LINE.match(line.strip())
        if m:
            pid, h, mi, s, call, args, ret, dur = m.groups()
            out.append((int(h) * 3600 + int(mi) * 60 + float(s), call, args, int(ret), float(dur)))
    return out


def strace_write(path):
    ev = parse_strace(path)
    t_mkdir = next(t for t, c, a, r, d in ev if c == "mkdir" and a.split(",")[0].endswith('checkpoints"'))
    opened = next((t, r) for t, c, a, r, d in ev
                  if c == "openat" and '.h5.partial"' in a and "O_CREAT" in a)
    t_open, fd = opened
    fsync = next((t, d) for t, c, a, r, d in ev if c == "fsync" and t > t_open)
    pw = [(r, d) for t, c, a, r, d in ev if c == "pwrite64" and t_open <= t < fsync[0]
          and a.startswith(f"{fd},")]
    t_latest = next(t for t, c, a, r, d in ev if c == "rename" and a.endswith('/latest"'))
    pw_bytes = sum(r for r, d in pw)
    print(f"write_prep_s={t_open - t_mkdir:.3f}  # write_checkpoint start (mkdir) -> H5Fcreate: "
          "collect, route, sort")
    print(f"write_hdf5_s={fsync[0] - t_open:.3f}  # H5Fcreate -> first fsync: ~60 datasets")
    print(f"write_pwrite_s={sum(d for r, d in pw):.3f} write_pwrite_calls={len(pw)} "
          f"write_pwrite_MB={pw_bytes / 1e6:.1f}  # inside write_hdf5_s")
    print(f"write_fsync_s={fsync[1]:.3f}  # H5Fflush -> MPI_File_sync")
    print(f"write_publish_s={t_latest - fsync[0] - fsync[1]:.3f}  # close, barrier, fsync, renames")
    print(f"write_total_s={t_latest - t_mkdir:.3f}")


def strace_read(path, name):
    """Every open of the file (H5Fis_hdf5 and H5Fopen each open it): preads until its close."""
    ev = parse_strace(path)
    open_fds, preads, t_first, t_last, opens = set(), [], None, None, 0
    for t, c, a, r, d in ev:
        if c == "openat" and r >= 0 and a.split(",")[1].strip().endswith(name + '"'):
            open_fds.add(r)
            opens += 1
            t_first = t if t_first is None else t_first
        elif c == "pread64" and int(a.split(",")[0]) in open_fds:
            preads.append((r, d))
        elif c == "close" and a.strip().isdigit() and int(a) in open_fds:
            open_fds.discard(int(a))
            t_last = t
    print(f"read_first_open_to_last_close_s={(t_last or ev[-1][0]) - (t_first or 0):.3f} "
          f"read_opens={opens} read_pread_calls={len(preads)} "
          f"read_pread_MB={sum(r for r, d in preads) / 1e6:.1f} read_pread_s={sum(d for r, d in preads):.3f}"
          "  # the HDF5 reads inside dem's read time")


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def span(xs, fmt):
    return f"{fmt.format(med(xs))} ({fmt.format(min(xs))}-{fmt.format(max(xs))})" if xs else ""


def summary(csv_path, diag_path=None, verify_path=None):
    rows = list(csv.DictReader(open(csv_path)))
    dd = defaultdict(list)
    for r in rows:
        if r["kind"].startswith("dd_"):
            dd[r["kind"]].append(r)
    dd_w = med([float(r["MBps"]) for r in dd["dd_write"]])
    contacts = {}
    if verify_path:
        size = None
        for line in open(verify_path):
            m = re.match(r"== (\S+), step 1", line)
            if m:
                size = m.group(1)
            m = re.match(r"INFO /contacts: (\d+) rows", line)
            if m and size:
                contacts.setdefault(size, int(m.group(1)))
    groups = defaultdict(lambda: defaultdict(list))
    for r in rows:
        if not r["kind"].startswith("dd_"):
            groups[(int(r["bodies"]), int(r["ranks"]), r["case"])][r["kind"]].append(r)
    reps = max((len(g["write"]) for g in groups.values()), default=0)
    print(f"Median of {reps} repetitions (min-max); MB = 1e6 B; dd write median {dd_w:.0f} MB/s.")
    print()
    print("| bodies | ranks | file MB | contacts | write s | write MB/s | write / dd | read s | read MB/s "
          "| 2nd write s (after restart) | 2nd write MB/s | 2nd / dd | set-up s | peak RSS MB/rank |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    verdicts = []
    for key in sorted(groups):
        bodies, ranks, case = key
        g = groups[key]
        w = [float(r["seconds"]) for r in g["write"]]
        wm = [float(r["MBps"]) for r in g["write"]]
        rd = [float(r["seconds"]) for r in g["read"]]
        rm = [float(r["MBps"]) for r in g["read"]]
        w2 = [float(r["seconds"]) for r in g["write_after_restart"]]
        w2m = [float(r["MBps"]) for r in g["write_after_restart"]]
        setup = [float(r["run_wall_s"]) - float(r["seconds"]) for r in g["write"]]
        rss = max(max(int(r["peak_rss_kb"]) for r in g["write"]),
                  max(int(r["peak_rss_kb"]) for r in g["read"])) / 1024
        mb = med([int(r["bytes"]) for r in g["write"]]) / 1e6
        frac, frac2 = med(wm) / dd_w, med(w2m) / dd_w
        verdicts.append((bodies, ranks, frac, frac2))
        print(f"| {bodies:,} | {ranks} | {mb:.1f} | {contacts.get(case, ''):,} | {span(w, '{:.2f}')} | "
              f"{span(wm, '{:.0f}')} | **{frac:.2f}** | {span(rd, '{:.2f}')} | {span(rm, '{:.0f}')} | "
              f"{span(w2, '{:.2f}')} | {span(w2m, '{:.0f}')} | {frac2:.2f} | {med(setup):.1f} | {rss:.0f} |")
    print()
    print("| dd (4 MiB blocks, same folder) | rounds | median MB/s | min-max | page cache |")
    print("|---|---|---|---|---|")
    labels = {"dd_write": "write, conv=fsync", "dd_read": "read after drop_caches",
              "dd_read_direct": "read, iflag=direct"}
    for kind in ("dd_write", "dd_read", "dd_read_direct"):
        xs = [float(r["MBps"]) for r in dd[kind]]
        if xs:
            modes = sorted({r["cache"] for r in dd[kind] if r["cache"]}) or ["-"]
            print(f"| {labels[kind]} | {len(xs)} | {med(xs):.0f} | {min(xs):.0f}-{max(xs):.0f} | "
                  f"{', '.join(modes)} |")
    modes = sorted({r["cache"] for r in rows if r["kind"] == "read"})
    print()
    print(f"Page cache before each restart: {', '.join(modes)}.")
    loads = [float(r["load1"]) for r in rows if r["load1"]]
    if loads:
        print(f"1-minute load at the launches: {min(loads):.2f}-{max(loads):.2f} (median {med(loads):.2f}).")
    print()
    for bodies, ranks, frac, frac2 in verdicts:
        ok = "met" if frac >= 0.5 else "NOT met"
        print(f"- {bodies:,} bodies, {ranks} rank(s): write {frac:.2f} of dd (target >= 0.5: {ok}); "
              f"write after restart {frac2:.2f}")
    if diag_path and os.path.exists(diag_path):  # DIAG=0 writes none
        kv = {}
        for line in open(diag_path):
            for k, v in re.findall(r"(\w+)=(-?\d+(?:\.\d+)?)(?=\s|$)", line.split("#")[0]):
                kv.setdefault(k, float(v))
        touch = [line.split() for line in open(diag_path) if line.startswith("touch ")]
        print()
        if "write_hdf5_s" in kv:
            io_s = kv["write_hdf5_s"] + kv["write_fsync_s"] + kv["write_publish_s"]
            mb = kv["write_pwrite_MB"]
            print(f"Where the write goes (strace time stamps, one write of {mb:.0f} MB on 1 rank, "
                  f"{kv['write_total_s']:.2f} s): before the file is created (collect, route, sort) "
                  f"{kv['write_prep_s']:.2f} s = {kv['write_prep_s'] / kv['write_total_s']:.0%}; "
                  f"HDF5 dataset writes {kv['write_hdf5_s']:.2f} s (pwrite {kv['write_pwrite_s']:.2f} s), "
                  f"fsync {kv['write_fsync_s']:.2f} s, close and publish {kv['write_publish_s']:.2f} s. "
                  f"The file part alone: {mb / io_s:.0f} MB/s = {mb / io_s / dd_w:.2f} of dd.")
        if "checkpoint_minflt" in kv and "nocheckpoint_minflt" in kv:
            extra = kv["checkpoint_minflt"] - kv["nocheckpoint_minflt"]
            line = (f"Minor page faults of the write: {extra:,.0f} more than the same run without a "
                    f"checkpoint = {extra * 4096 / 1e9:.2f} GB of fresh 4 KiB pages for a "
                    f"{kv.get('write_pwrite_MB', 0) / 1e3:.2f} GB file")
            if touch:
                us = float(next(t for t in touch if t[2] == "0")[5])
                line += (f"; at the measured first-touch cost of {us:.1f} us per page that is "
                         f"{extra * us * 1e-6:.1f} s of the {kv['checkpoint_write_s']:.1f} s write")
            print(line + ".")
        if "hugetlb_write_s" in kv:
            print(f"With GLIBC_TUNABLES=glibc.malloc.hugetlb=1 (no code change): write "
                  f"{kv['hugetlb_write_s']:.2f} s (default {kv['checkpoint_write_s']:.2f} s), read "
                  f"{kv['hugetlb_read_s']:.2f} s, write after restart {kv['hugetlb_write_after_restart_s']:.2f} s, "
                  f"{kv['hugetlb_minflt']:,.0f} minor faults for the whole run.")
        print()
        print("Diagnostics (one rank, DIAG_SIZE case):")
        print()
        print("```")
        for line in open(diag_path):
            print(line.rstrip())
        print("```")


def main():
    cmd = sys.argv[1]
    if cmd == "strace-write":
        strace_write(sys.argv[2])
    elif cmd == "strace-read":
        strace_read(sys.argv[2], sys.argv[3])
    else:
        summary(*sys.argv[2:5])


if __name__ == "__main__":
    main()
