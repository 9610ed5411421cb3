#!/bin/bash
# The shipped cases are sound (DESIGN.md invariant 5 for our own files):
#  - every config under cases/ validates (`dem check`: keys, types, meshes, templates);
#  - the case builders (cases/*/make_case.py), run on a copy of cases/, write exactly the configs
#    and meshes that are committed: a config edited by hand, or a builder changed without its
#    files rewritten, fails here.
# usage: check_shipped_cases.sh DEM SOURCE_DIR
set -euo pipefail
dem=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0 n=0
while IFS= read -r f; do
  n=$((n + 1))
  if ! "$dem" check "$f" > /dev/null 2> "$work/err"; then
    echo "FAIL: dem check $f:"; cat "$work/err"; fail=1
  fi
done < <(find "$src/cases" -name '*.toml' | sort)
[ "$n" -ge 40 ] || { echo "FAIL: only $n configs found under $src/cases"; fail=1; }
cp -r "$src/cases" "$work/cases"
for builder in "$work"/cases/*/make_case.py; do
  /usr/bin/python3 "$builder" || { echo "FAIL: $builder exited $?"; fail=1; }
done
if ! diff -r -x __pycache__ "$src/cases" "$work/cases"; then
  echo "FAIL: the files above differ from what cases/*/make_case.py writes (rerun the builder)"
  fail=1
fi
[ "$fail" -eq 0 ] && echo "check_shipped_cases: $n configs validate; the builders reproduce their files"
exit "$fail"
