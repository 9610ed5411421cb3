#!/usr/bin/env bash
# Regression test of bad input (DESIGN.md invariant 5, STYLE.md section 3 "Errors"): every bad
# case file, mesh or command line in the table below must be rejected before any work, with exit
# code exactly 2, a message on stderr that names the file/line, the key and what is allowed, and
# the output folder untouched. Control cases (expected exit 0) make sure dem does not reject all.
#
# Usage: check_bad_inputs.sh PATH/TO/dem
# Environment: DEM_LAUNCHER (e.g. "mpirun -np 1") is put in front of dem; default: none
# (a singleton MPI run). DEM_CASE_TIMEOUT: seconds per case (default 60).
#
# For each case: a fresh output folder OUT holding a sentinel summary.json, a fresh empty working
# folder as the current directory (so a run that ignores --out and writes out/<name> is caught),
# then `dem ARGS`. Checks, for expected exit 2: exit code, each expected fragment in stderr, the
# sentinel byte-identical and alone in OUT, the working folder empty. For expected exit 0: each
# fragment in stdout, and (run) a new summary.json with a state_hash; (check) nothing written.
set -u

if [[ $# -ne 1 || ! -x "$1" ]]; then
  echo "usage: $0 PATH/TO/dem (an executable)" >&2
  exit 64
fi
DEM=$(realpath "$1")
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CASES="$HERE/bad_inputs"
read -r -a LAUNCHER <<< "${DEM_LAUNCHER:-}"
CASE_TIMEOUT=${DEM_CASE_TIMEOUT:-60}
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT

# Expectations, one line per case:  name | exit code | dem arguments | expected fragments
# Arguments are split on blanks (no quoting); @C@ is the bad_inputs folder, @OUT@ the output
# folder with the sentinel. Fragments are separated by " ;; " and looked for, verbatim, in stderr
# (exit 2) or stdout (exit 0).
EXPECTATIONS=$(cat <<'EOF'
syntax_error              | 2 | run @C@/syntax_error.toml --out @OUT@              | dem: input error: ;; syntax_error.toml:8:8: ;; not valid TOML ;; expected value
unknown_key               | 2 | run @C@/unknown_key.toml --out @OUT@               | unknown_key.toml:15: ;; unknown key 'materials[0].frictoin'
wrong_type                | 2 | run @C@/wrong_type.toml --out @OUT@                | wrong_type.toml:12:11: ;; key 'materials[0].density' ;; heavy ;; expected a number
negative_radius           | 2 | run @C@/negative_radius.toml --out @OUT@           | negative_radius.toml:34:10: ;; key 'bodies[0].radius' = -0.005 ;; must be > 0 (m)
zero_density              | 2 | run @C@/zero_density.toml --out @OUT@              | zero_density.toml:12:11: ;; key 'materials[0].density' = 0.0 ;; must be > 0 (kg/m^3)
empty_region              | 2 | run @C@/empty_region.toml --out @OUT@              | empty_region.toml:33:10: ;; key 'bodies[0].region' ;; empty region: hi[2] ;; must exceed lo[2]
random_overfull           | 2 | run @C@/random_overfull.toml --out @OUT@           | random_overfull.toml:30:1: ;; bodies[0] ;; count = 500 ;; enlarge the region or lower count
missing_stl               | 2 | run @C@/missing_stl.toml --out @OUT@               | missing_stl.toml:30:1: ;; walls[1].file ;; no_such_lid.stl ;; no such file
open_mesh_required_closed | 2 | run @C@/open_mesh_required_closed.toml --out @OUT@ | open_mesh_required_closed.toml:30:1: ;; walls[1].file ;; open_square.stl ;; is not closed ;; require_closed = false
degenerate_stl            | 2 | run @C@/degenerate_stl.toml --out @OUT@            | degenerate_stl.toml:30:1: ;; walls[1].file ;; degenerate_triangle.stl ;; triangle 2 is degenerate
dt_above_critical         | 2 | run @C@/dt_above_critical.toml --out @OUT@         | dt_above_critical.toml:7: ;; key 'numerics.dt' = 0.001 ;; exceeds the critical time step ;; allow_dt_above_critical
stage_without_bound       | 2 | run @C@/stage_without_bound.toml --out @OUT@       | stage_without_bound.toml:38: ;; stages[0] ;; needs max_steps or max_time
unknown_material          | 2 | run @C@/unknown_material.toml --out @OUT@          | unknown_material.toml:32:12: ;; key 'bodies[0].material' = 'granite' ;; names no [[materials]] entry
set_unknown_entry         | 2 | run @C@/good.toml --out @OUT@ --set stages.nosuch.max_steps=5 | --set stages.nosuch.max_steps=5 ;; no entry 'nosuch'
set_value_not_toml        | 2 | run @C@/good.toml --out @OUT@ --set stages.settle.max_steps=abc | --set stages.settle.max_steps=abc ;; not valid TOML ;; strings need quotes
set_without_equals        | 2 | run @C@/good.toml --out @OUT@ --set stages.settle.max_steps | --set stages.settle.max_steps ;; expected key=value
stage_mass_scale_below_1  | 2 | run @C@/good.toml --out @OUT@ --set stages.settle.materials.grain.mass_scale=0.5 | key 'stages[0].materials.grain.mass_scale' = 0.5 ;; must be >= 1
stage_mass_scale_on_wall  | 2 | run @C@/good.toml --out @OUT@ --set stages.settle.materials.steel.mass_scale=2 | key 'stages[0].materials.steel.mass_scale' = 2 ;; not to a wall material
stage_min_time_negative   | 2 | run @C@/good.toml --out @OUT@ --set stages.settle.min_time=-1.0 | key 'stages[0].min_time' = -1.0 ;; must be >= 0 (s)
set_unknown_key           | 2 | run @C@/good.toml --out @OUT@ --set numerics.skinn=0.1 | --set numerics.skinn=0.1: unknown key 'numerics.skinn'
balance_unknown           | 2 | run @C@/good.toml --out @OUT@ --set decomposition.balance="metis" | key 'decomposition.balance' = 'metis' ;; must be "work" ;; or "pebbles"
cost_negative             | 2 | run @C@/good.toml --out @OUT@ --set decomposition.cost_bond=-3 | key 'decomposition.cost_bond' = -3 ;; must be an integer cost per item and step, 0 to 1000000
costs_all_zero            | 2 | run @C@/good.toml --out @OUT@ --set decomposition.cost_body=0 --set decomposition.cost_pebble=0 --set decomposition.cost_pair=0 --set decomposition.cost_bond=0 | key 'decomposition.cost_body' = 0 ;; must not all be 0
cli_unknown_option        | 2 | run @C@/good.toml --out @OUT@ --bogus              | --bogus ;; not expected
cli_no_subcommand         | 2 | frobnicate @C@/good.toml                           | A subcommand is required
cli_out_is_a_file         | 2 | run @C@/good.toml --out @OUT@/summary.json         | dem: input error: ;; --out ;; summary.json
missing_case_file         | 2 | run @C@/no_such_case.toml --out @OUT@              | no_such_case.toml ;; cannot open the case file
check_missing_case_file   | 2 | check @C@/no_such_case.toml                        | no_such_case.toml ;; cannot open the case file
check_wrong_type          | 2 | check @C@/wrong_type.toml                          | wrong_type.toml:12:11: ;; key 'materials[0].density' ;; expected a number
check_open_mesh           | 2 | check @C@/open_mesh_required_closed.toml           | open_mesh_required_closed.toml:30:1: ;; walls[1].file ;; is not closed
check_dt_above_critical   | 2 | check @C@/dt_above_critical.toml                   | dt_above_critical.toml:7: ;; key 'numerics.dt' ;; exceeds the critical time step
missing_contact_pair      | 2 | run @C@/missing_contact_pair.toml --out @OUT@      | missing_contact_pair.toml ;; contact_pairs ;; grain ;; sand
stage_kratio_zero         | 2 | run @C@/stage_kratio_zero.toml --out @OUT@         | stage_kratio_zero.toml:40: ;; stages[0].materials.grain.kratio ;; must be > 0
lattice_count_zero        | 2 | run @C@/lattice_count_zero.toml --out @OUT@        | lattice_count_zero.toml:35: ;; key 'bodies[0].count' = 0 ;; must be >= 1
duplicate_stage_name      | 2 | run @C@/duplicate_stage_name.toml --out @OUT@      | duplicate_stage_name.toml:42: ;; key 'stages[1].name' = 'settle' ;; already defined
check_stage_max_time_inf  | 2 | check @C@/stage_max_time_inf.toml                  | stage_max_time_inf.toml:39: ;; key 'stages[0].max_time' = inf ;; expected a finite number
template_open_mesh        | 2 | run @C@/template_open_mesh.toml --out @OUT@        | template_open_mesh.toml ;; templates[0] ;; template 'rock' ;; open_square.stl ;; not closed
template_bad_pebble       | 2 | run @C@/template_bad_pebble.toml --out @OUT@       | template_bad_pebble.toml ;; key 'templates[0].pebbles' ;; radius > 0
replace_unknown_template  | 2 | run @C@/replace_unknown_template.toml --out @OUT@  | replace_unknown_template.toml ;; stages[0].replace_spheres.template' = 'boulder' ;; names no [[templates]] entry
geogrid_sparse_rib        | 2 | run @C@/geogrid_sparse_rib.toml --out @OUT@        | geogrid_sparse_rib.toml:25:1: bodies[0]: geogrid: rib spacing ;; exceeds 2 radius ;; use rib_particles >= 6
unknown_bond_model        | 2 | run @C@/unknown_bond_model.toml --out @OUT@        | unknown_bond_model.toml:29:14: ;; key 'bodies[0].bond_model' = 'pp_glue' ;; names no [[bond_models]] entry
empty_selection           | 2 | run @C@/empty_selection.toml --out @OUT@           | empty_selection.toml:34:1: selections[0] ;; selection 'left' holds no body
bond_kratio_negative      | 2 | check @C@/bond_kratio_negative.toml                | bond_kratio_negative.toml:21:10: ;; key 'bond_models[0].kratio' = -10000.0 ;; must be > 0
bond_unknown_body         | 2 | run @C@/bond_unknown_body.toml --out @OUT@         | bond_unknown_body.toml:48:1: bonds[0] ;; names body 42; bodies are 1..8
servo_two_areas           | 2 | check @C@/../../verification/servo_confine.toml --set stages.confine.walls.top.servo.area=0.01 | servo_confine.toml ;; stages[1].walls.top.servo ;; give the loaded area once
servo_negative_stress     | 2 | check @C@/../../verification/servo_confine.toml --set stages.confine.walls.side.servo.stress_kPa=-5 | key 'stages[1].walls.side.servo.stress_kPa' = -5 ;; must be > 0 (compression)
servo_with_velocity       | 2 | check @C@/../../verification/servo_confine.toml --set stages.confine.walls.top.velocity=[0,0,-1] | stages[1].walls.top.velocity ;; a servo-controlled wall has no set velocity
servo_no_speed            | 2 | check @C@/../../verification/servo_confine.toml --set stages.confine.walls.top.servo.max_velocity=0 | key 'stages[1].walls.top.servo.max_velocity' = 0 ;; must be > 0 (m/s)
triaxial_report_not_cyl   | 2 | check @C@/../../../cases/triaxial/mini.toml --set report.cylinder="top" | --set report.cylinder="top" ;; key 'report.cylinder' = 'top' ;; must name a cylinder wall ('top' is a plane)
triaxial_unload_first     | 2 | check @C@/../../../cases/triaxial/mini.toml --set report.unload_stage="pour" | key 'report.unload_stage' = 'pour' ;; must come after load_stage
triaxial_no_such_stage    | 2 | check @C@/../../../cases/triaxial/mini.toml --set report.load_stage="press" | key 'report.load_stage' = 'press' ;; names no [[stages]] entry
inside_wall_plane         | 2 | check @C@/../../../cases/triaxial/mini.toml --set bodies.0.inside_wall="top" | key 'bodies[0].inside_wall' = 'top' ;; must name a cylinder wall with side = "inside"
shear_no_such_stage       | 2 | check @C@/../../../cases/direct_shear/mini_spheres.toml --set report.shear_stage="slide" | key 'report.shear_stage' = 'slide' ;; names no [[stages]] entry
shear_fabric_not_sorted   | 2 | check @C@/../../../cases/direct_shear/mini_spheres.toml --set report.fabric_at_mm=[5.0,0.0] | key 'report.fabric_at_mm' ;; increasing list of slides
shear_push_zero           | 2 | check @C@/../../../cases/direct_shear/mini_spheres.toml --set stages.shear.walls.platen_25.servo.push_direction=[0.0,0.0,0.0] | key 'stages[3].walls.platen_25.servo.push_direction' ;; must be a non-zero vector
shear_window_negative     | 2 | check @C@/../../../cases/direct_shear/mini_spheres.toml --set report.peak_window_mm=-1 | key 'report.peak_window_mm' = -1 ;; must be >= 0 (mm of slide)
shear_ramp_negative       | 2 | check @C@/../../../cases/direct_shear/mini_spheres.toml --set stages.shear.walls.lower_25.ramp_time=-1.0 | key 'stages[3].walls.lower_25.ramp_time' = -1.0 ;; must be > 0 (s)
insert_unknown_stage      | 2 | check @C@/../../../cases/footing/mini.toml --set bodies.layer_1.insert_at_stage="pour" | bodies[0] ;; key 'insert_at_stage' = "pour" ;; names no [[stages]] entry
insert_nothing_at_start   | 2 | check @C@/../../../cases/footing/mini.toml --set bodies.layer_1.insert_at_stage="relax_1" | mini.toml ;; no body is in the run as the first stage begins
stop_stress_unknown_wall  | 2 | check @C@/../../../cases/footing/mini.toml --set stages.load.stop_wall_stress.wall="lid" | key 'stages[10].stop_wall_stress.wall' = 'lid' ;; names no [[walls]] entry
stop_stress_zero_area     | 2 | check @C@/../../../cases/footing/mini.toml --set stages.load.stop_wall_stress.area=0.0 | key 'stages[10].stop_wall_stress.area' = 0.0 ;; must be > 0 (m^2)
place_above_negative      | 2 | check @C@/../../../cases/footing/mini.toml --set stages.approach.walls.footing.place_above=-0.001 | key 'stages[9].walls.footing.place_above' = -0.001 ;; must be >= 0 (m)
place_above_plane         | 2 | check @C@/../../../cases/footing/mini.toml --set stages.approach.walls.top.place_above=0.001 | key 'stages[9].walls.top.place_above' ;; applies to a mesh wall
stop_speed_zero           | 2 | check @C@/../../../cases/footing/mini.toml --set stages.compact.stop_speed=0 | key 'stages[7].stop_speed' = 0 ;; must be > 0 (m/s
end_run_on_unknown        | 2 | check @C@/../../../cases/footing/ladder_check.toml --set stages.load_10kPa.end_run_on=["plunge"] | key 'stages[7].end_run_on' ;; 'plunge' is not an end reason ;; stop_wall_travel max_steps max_time
stop_wall_travel_zero     | 2 | check @C@/../../../cases/footing/ladder_check.toml --set stages.load_10kPa.stop_wall_travel.distance=0 | key 'stages[7].stop_wall_travel.distance' = 0 ;; must be > 0 (m)
stop_wall_travel_no_wall  | 2 | check @C@/../../../cases/footing/ladder_check.toml --set stages.load_10kPa.stop_wall_travel.wall="nope" | key 'stages[7].stop_wall_travel.wall' = 'nope' ;; names no [[walls]] entry
stop_wall_rest_zero_time  | 2 | check @C@/../../../cases/footing/ladder_check.toml --set stages.load_10kPa.stop_wall_rest.time=0 | key 'stages[7].stop_wall_rest.time' = 0 ;; must be > 0 (s): the window
stop_wall_travel_since    | 2 | check @C@/../../../cases/footing/ladder_check.toml --set stages.load_20kPa.stop_wall_travel.since="load_90kPa" | key 'stages[8].stop_wall_travel.since' = 'load_90kPa' ;; names no earlier [[stages]] entry
mass_scale_below_one      | 2 | check @C@/../../../cases/footing/mini.toml --set materials.pp.mass_scale=0.5 | key 'materials[1].mass_scale' = 0.5 ;; must be >= 1
replace_unknown_group     | 2 | check @C@/../../../cases/footing/mini.toml --set stages.relax_1.replace_spheres.of=["layer_9"] | key 'stages[1].replace_spheres.of' ;; names no [[bodies]] group 'layer_9'
footing_report_no_soil    | 2 | check @C@/../../../cases/footing/mini.toml --set report.soil="everything" | key 'report.soil' = 'everything' ;; names no [[selections]] entry
footing_report_no_stage   | 2 | check @C@/../../../cases/footing/mini.toml --set report.load_stage="press" | key 'report.load_stage' = 'press' ;; names no [[stages]] entry
good                      | 0 | run @C@/good.toml --out @OUT@ --quiet               |
good_clumps               | 0 | run @C@/good_clumps.toml --out @OUT@               | template dumbbell (pebbles): 2 pebbles ;; [settle] done: 20 steps
good_verbose_set          | 0 | run @C@/good.toml --out @OUT@ --set stages.settle.max_steps=5 --set stages.0.min_steps=2 | [settle] done: 5 steps ;; ended by max_steps
good_min_time_defers_stop | 0 | run @C@/good.toml --out @OUT@ --set stages.settle.stop_speed=100 --set stages.settle.max_steps=400 --set stages.settle.min_time=0.001 | [settle] done: 160 steps ;; ended by stop_speed
good_geogrid              | 0 | run @C@/good_geogrid.toml --out @OUT@              | case good_geogrid: 271 bodies ;; [pull] done: 20 steps
good_bonds                | 0 | run @C@/good_bonds.toml --out @OUT@                | case good_bonds: 8 bodies ;; [settle] done: 20 steps
shipped_cantilever        | 0 | check @C@/../../../cases/cantilever/cantilever.toml  | cantilever.toml: valid ;; "bodies": 1576
shipped_tensile_md        | 0 | check @C@/../../../cases/geogrid_tensile/tensile_md.toml | tensile_md.toml: valid ;; "bodies": 920
shipped_tensile_xmd       | 0 | check @C@/../../../cases/geogrid_tensile/tensile_xmd.toml | tensile_xmd.toml: valid ;; "bodies": 720
good_check                | 0 | check @C@/good.toml                                | good.toml: valid ;; "dt_mode": "auto"
shipped_footing_default   | 0 | check @C@/../../../cases/footing/default.toml | default.toml: valid ;; "bodies": 0
good_templates            | 0 | check @C@/good_templates.toml                      | good_templates.toml: valid ;; "pebbles": 79 ;; "union_over_mesh_volume": 0.94385
EOF
)

SENTINEL='{"sentinel": "written by check_bad_inputs.sh; dem must not touch it"}'
failures=()
n_cases=0
cases_listing_before=$(cd "$CASES" && ls -A)

trim() {
  local s=$1
  s="${s#"${s%%[![:space:]]*}"}"
  printf '%s' "${s%"${s##*[![:space:]]}"}"
}

# Records one failed check of case $1 with message $2.
fail() {
  failures+=("$1: $2")
  echo "  FAIL: $2"
}

# True when folder $1 holds exactly the sentinel summary.json, byte for byte.
sentinel_intact() {
  local entries
  entries=$(cd "$1" && ls -A)
  [[ "$entries" == "summary.json" ]] && [[ "$(cat "$1/summary.json")" == "$SENTINEL" ]]
}

run_case() {
  local name=$1 want_rc=$2 args_text=$3 fragments_text=$4
  local dir="$SCRATCH/$name" out="$SCRATCH/$name/out" cwd="$SCRATCH/$name/cwd"
  mkdir -p "$out" "$cwd"
  printf '%s' "$SENTINEL" > "$out/summary.json"
  args_text=${args_text//@C@/$CASES}
  args_text=${args_text//@OUT@/$out}
  local -a args
  read -r -a args <<< "$args_text"
  echo "[$name] dem ${args[*]}"
  local rc=0
  (cd "$cwd" && timeout "$CASE_TIMEOUT" "${LAUNCHER[@]}" "$DEM" "${args[@]}") \
      > "$dir/stdout" 2> "$dir/stderr" || rc=$?
  local stream="$dir/stderr"
  [[ "$want_rc" == 0 ]] && stream="$dir/stdout"
  local failed_before=${#failures[@]}
  [[ "$rc" == "$want_rc" ]] || fail "$name" "exit code $rc, expected $want_rc"
  local fragment
  while [[ -n "$fragments_text" ]]; do
    if [[ "$fragments_text" == *" ;; "* ]]; then
      fragment=${fragments_text%% ;; *}
      fragments_text=${fragments_text#* ;; }
    else
      fragment=$fragments_text
      fragments_text=""
    fi
    fragment=$(trim "$fragment")
    [[ -z "$fragment" ]] && continue
    grep -qF -- "$fragment" "$stream" || fail "$name" "$(basename "$stream") lacks: $fragment"
  done
  if [[ "$want_rc" == 0 && "${args[0]}" == run ]]; then
    grep -q '"state_hash"' "$out/summary.json" 2>/dev/null ||
      fail "$name" "the run wrote no new summary.json with a state_hash into --out"
    [[ -s "$out/series.csv" ]] || fail "$name" "the run wrote no series.csv into --out"
  else
    sentinel_intact "$out" ||
      fail "$name" "output folder touched: now holds [$(cd "$out" && ls -A | tr '\n' ' ')]"
  fi
  [[ -z "$(ls -A "$cwd")" ]] ||
    fail "$name" "files written into the working folder: $(cd "$cwd" && ls -A | tr '\n' ' ')"
  if [[ ${#failures[@]} -gt $failed_before ]]; then
    echo "  stderr: $(head -c 1500 "$dir/stderr")"
  else
    echo "  ok"
  fi
}

while IFS='|' read -r name want_rc args_text fragments_text; do
  name=$(trim "$name")
  [[ -z "$name" || "$name" == \#* ]] && continue
  n_cases=$((n_cases + 1))
  run_case "$name" "$(trim "$want_rc")" "$(trim "$args_text")" "$fragments_text"
done <<< "$EXPECTATIONS"

[[ "$(cd "$CASES" && ls -A)" == "$cases_listing_before" ]] ||
  failures+=("bad_inputs folder: files were created next to the case files")

echo
if [[ ${#failures[@]} -eq 0 ]]; then
  echo "all $n_cases cases behaved as expected"
  exit 0
fi
printf '%s\n' "${failures[@]}" | cut -d: -f1 | uniq > "$SCRATCH/failed_cases"
echo "$(wc -l < "$SCRATCH/failed_cases") of $n_cases cases failed ($(tr '\n' ' ' < "$SCRATCH/failed_cases")):"
printf '  %s\n' "${failures[@]}"
exit 1
