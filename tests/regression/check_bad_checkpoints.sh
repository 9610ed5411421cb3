#!/usr/bin/env bash
# DESIGN.md invariant 5 for checkpoints: every way a checkpoint can be wrong is refused before
# any work with exit code 2 and a message naming the file and the fault, and the run's folder
# (its good checkpoint, latest, series.csv) is left as it was. A good checkpoint restarts; one
# written with another config restarts only with --allow-config-change; `dem info` describes a
# good file and refuses a broken one. Usage: check_bad_checkpoints.sh DEM
set -euo pipefail
dem=$1
here=$(cd "$(dirname "$0")" && pwd)
config="$here/../equivalence/bonded_sheet.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3  # Debian's python3-h5py
out="$work/run"
mpirun -np 1 "$dem" run "$config" --out "$out" --quiet --stop-at-step 2500 > "$work/first.log" 2>&1 ||
  { cat "$work/first.log"; echo "FAIL: could not make the good checkpoint"; exit 1; }
good="$out/checkpoints/$(cat "$out/checkpoints/latest")"
[ -f "$good" ] || { echo "FAIL: no checkpoint written"; exit 1; }
snapshot() { (cd "$out" && find . -type f -exec md5sum {} + | sort); }
before=$(snapshot)
failures=0

# expect NAME FRAGMENT FILE [extra dem args]: restarting from FILE exits 2 naming FRAGMENT.
expect() {
  local name=$1 fragment=$2 file=$3; shift 3
  local log="$work/$name.log" rc=0
  mpirun -np 1 "$dem" run "$config" --out "$out" --quiet --restart "$file" "$@" > "$log" 2>&1 || rc=$?
  if [ "$rc" -ne 2 ] || ! grep -qF -- "$fragment" "$log"; then
    echo "FAIL $name: exit $rc, expected 2 with '$fragment':"; sed 's/^/    /' "$log"
    failures=$((failures + 1))
  elif [ "$(snapshot)" != "$before" ]; then
    echo "FAIL $name: the run folder changed"; failures=$((failures + 1))
  else
    echo "ok   $name: $(grep -m1 'input error' "$log" | cut -c1-150)"
  fi
}

# mutate NAME PYTHON: a copy of the good checkpoint changed by PYTHON (h5py file object f).
mutate() {
  cp "$good" "$work/$1.h5"
  "$py" - "$work/$1.h5" <<PY
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    $2
PY
}

: > "$work/empty.h5"
expect zero_bytes "the file is empty (0 bytes)" "$work/empty.h5"
head -c 20000 "$good" > "$work/truncated.h5"
expect truncated "cannot be opened (truncated or damaged)" "$work/truncated.h5"
echo "not a checkpoint" > "$work/text.h5"
expect not_hdf5 "not an HDF5 file" "$work/text.h5"
"$py" -c "import h5py, sys; f = h5py.File(sys.argv[1], 'w'); f['x'] = [1, 2, 3]" "$work/foreign.h5"
expect foreign_hdf5 "not a geogrid-dem checkpoint" "$work/foreign.h5"
expect missing_file "no such file" "$work/nothing_here.h5"
mutate schema 'f.attrs["schema_version"] = np.int64(99)'
expect wrong_schema "schema version 99; this dem reads version 2" "$work/schema.h5"
mutate incomplete 'del f.attrs["complete"]'
expect incomplete "incomplete (no complete mark" "$work/incomplete.h5"
mutate other_case 'f.attrs["case_name"] = np.bytes_("footing")'
expect other_case "written by case 'footing'" "$work/other_case.h5"
mutate missing_group 'del f["bonds"]'
expect missing_group "dataset /bonds/key1 is missing" "$work/missing_group.h5"
mutate missing_dataset 'del f["bodies/q"]'
expect missing_dataset "dataset /bodies/q is missing" "$work/missing_dataset.h5"
mutate short_dataset 'x = f["bodies/x"][:-1]; del f["bodies/x"]; f["bodies/x"] = x'
expect short_dataset "/bodies/x has" "$work/short_dataset.h5"
mutate wrong_type 'g = f["bodies/gid"][:].astype("f8"); del f["bodies/gid"]; f["bodies/gid"] = g'
expect wrong_type "dataset /bodies/gid holds float64, expected int64" "$work/wrong_type.h5"
mutate wrong_shape 'x = f["bodies/x"][:, :2]; del f["bodies/x"]; f["bodies/x"] = x'
expect wrong_shape "dataset /bodies/x has the wrong shape" "$work/wrong_shape.h5"
mutate duplicate_gid 'g = f["bodies/gid"]; g[1] = g[0]'
expect duplicate_gid "/bodies/gid is not sorted without duplicates" "$work/duplicate_gid.h5"
mutate bad_template 'f["bodies/template"][0] = 7'
expect bad_template "template 7 of" "$work/bad_template.h5"
mutate bad_bond 'f["bonds/model"][3] = 5'
expect bad_bond "/bonds row 3" "$work/bad_bond.h5"
mutate orphan_contact 'f["contacts/key2"][0] = (1 << 46) << 16'
expect orphan_contact "/contacts row 0" "$work/orphan_contact.h5"
mutate bad_stage 'f["case"].attrs["stage_name"] = np.bytes_("press")'
expect bad_stage "is at stage 0 'press'" "$work/bad_stage.h5"
mutate walls 'f["walls"].attrs["names"] = np.bytes_("floor\nlid")'
expect other_walls "holds walls [floor, lid]" "$work/walls.h5"
expect config_changed "written with config hash" "$good" --set materials.0.friction=0.4
expect mass_changed "a restart cannot change a density or mass_scale" "$good" --allow-config-change --set materials.0.mass_scale=50
expect density_changed "a restart cannot change a density or mass_scale" "$good" --allow-config-change --set materials.1.density=2000.0
# Selections: a checkpoint with a selection the config lacks restarts only when allowed (the
# selection is dropped, with a warning); one that lacks a selection of the config never does.
mutate extra_selection 'f["case"].attrs["selection_names"] = np.bytes_("left\nright\nsheet"); sf = f["case/selection_first"][:]; del f["case/selection_first"]; f["case/selection_first"] = np.append(sf, sf[-1])'
expect extra_selection "its selections differ from the config's" "$work/extra_selection.h5"
mutate missing_selection 'f["case"].attrs["selection_names"] = np.bytes_("left"); sf = f["case/selection_first"][:2]; del f["case/selection_first"]; f["case/selection_first"] = sf; g = f["case/selection_gid"][:sf[-1]]; del f["case/selection_gid"]; f["case/selection_gid"] = g'
expect missing_selection "it has no selection 'right' of the config" "$work/missing_selection.h5" --allow-config-change
rc=0
mpirun -np 1 "$dem" run "$config" --out "$work/branch" --quiet --restart "$work/extra_selection.h5" \
    --allow-config-change --stop-at-step 2600 > "$work/branch.log" 2>&1 || rc=$?
if [ "$rc" -eq 0 ] && grep -qF "its selection 'sheet' is not in the config and is dropped" "$work/branch.log"; then
  echo "ok   dropped_selection: restarts, warns"
else
  echo "FAIL dropped_selection: exit $rc"; cat "$work/branch.log"; failures=$((failures + 1))
fi
# Report rows of another layout: refused, or dropped with a warning when allowed.
mutate report_width 'f["case"].attrs["report_columns"] = np.int64(3); del f["case/report_rows"]; f["case/report_rows"] = np.zeros((2, 3))'
expect report_width "its report rows have 3 values" "$work/report_width.h5"
rc=0
mpirun -np 1 "$dem" run "$config" --out "$work/branch2" --quiet --restart "$work/report_width.h5" \
    --allow-config-change --stop-at-step 2600 > "$work/branch2.log" 2>&1 || rc=$?
if [ "$rc" -eq 0 ] && grep -qF "its 2 report rows have 3 values" "$work/branch2.log" &&
   grep -qF "dropped, the report starts at the restart" "$work/branch2.log"; then
  echo "ok   dropped_report_rows: restarts, warns"
else
  echo "FAIL dropped_report_rows: exit $rc"; cat "$work/branch2.log"; failures=$((failures + 1))
fi

rm -rf "$work/fresh"
rc=0
mpirun -np 1 "$dem" run "$config" --out "$work/fresh" --quiet --restart latest > "$work/latest.log" 2>&1 || rc=$?
if [ "$rc" -eq 2 ] && grep -qF "no checkpoint in" "$work/latest.log"; then
  echo "ok   no_latest: $(grep -m1 'input error' "$work/latest.log" | cut -c1-150)"
else
  echo "FAIL no_latest: exit $rc"; cat "$work/latest.log"; failures=$((failures + 1))
fi

# dem info: a good file is described, a broken one refused.
if "$dem" info "$good" > "$work/info.log" 2>&1 && grep -q "/bodies/gid  " "$work/info.log" &&
   grep -q "stage 0 'pull'" "$work/info.log"; then
  echo "ok   info: $(sed -n 3p "$work/info.log")"
else
  echo "FAIL info:"; cat "$work/info.log"; failures=$((failures + 1))
fi
rc=0; "$dem" info "$work/truncated.h5" > "$work/info_bad.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL info of a truncated file: exit $rc"; failures=$((failures + 1)); }

# The good checkpoint still restarts; with another config only when allowed (and says so).
mpirun -np 1 "$dem" run "$config" --out "$out" --quiet --restart latest --allow-config-change \
    --set materials.0.friction=0.4 > "$work/allowed.log" 2>&1 ||
  { echo "FAIL: --allow-config-change did not restart"; cat "$work/allowed.log"; failures=$((failures + 1)); }
grep -q "allowed by --allow-config-change" "$work/allowed.log" ||
  { echo "FAIL: no warning for the changed config"; failures=$((failures + 1)); }
mpirun -np 1 "$dem" run "$config" --out "$out" --quiet --restart "$good" > "$work/good.log" 2>&1 &&
  [ -f "$out/done" ] ||
  { echo "FAIL: the good checkpoint did not restart"; cat "$work/good.log"; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] || { echo "FAIL: $failures check(s)"; exit 1; }
echo "all bad checkpoints refused; the good one restarts"
