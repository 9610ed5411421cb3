"""The pass/fail bookkeeping the regression check scripts share (check_*.py)."""
import sys

failures = []


def check(ok, what):
    """Prints one check's outcome and records a failure."""
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def finish(name):
    """Exits non-zero if any check failed."""
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print(f"all {name} checks passed")
