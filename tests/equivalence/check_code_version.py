#!/usr/bin/env python3
"""The code version a checkpoint records is the one the binary was built with, and names the
commit the checkout is at now (git describe; "-dirty" is left out of the comparison, as the tree
may change between the build and this test), so a checkpoint tells which code wrote it.
Usage: check_code_version.py CHECKPOINT.h5 VERSION_HEADER SOURCE_DIR"""
import re
import subprocess
import sys

import h5py

checkpoint, header, source = sys.argv[1:4]
recorded = h5py.File(checkpoint, "r").attrs["code_version"]
recorded = recorded.decode() if isinstance(recorded, bytes) else str(recorded)
m = re.search(r'DEM_CODE_VERSION "([^"]*)"', open(header).read())
if not m:
    sys.exit(f"FAIL: no DEM_CODE_VERSION in {header}")
if recorded != m.group(1):
    sys.exit(f"FAIL: checkpoint says '{recorded}', the build header '{m.group(1)}'")
try:
    now = subprocess.run(["git", "-C", source, "describe", "--always", "--abbrev=7"],
                         capture_output=True, text=True, check=True).stdout.strip()
except (OSError, subprocess.CalledProcessError):
    print(f"ok: code_version '{recorded}' (no git checkout to compare with)")
    sys.exit(0)
if not recorded.removesuffix(")").removesuffix("-dirty").endswith(f"({now}"):
    sys.exit(f"FAIL: checkpoint says '{recorded}', the checkout is at '{now}': rebuild")
print(f"ok: code_version '{recorded}'")
