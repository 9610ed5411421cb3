# Regression tests that run the dem executable on shipped configs.

# Bad input (DESIGN.md invariant 5): every case in bad_inputs/ must exit 2 with a precise message
# and leave its output folder untouched; a good control case must exit 0.
add_test(NAME regression_bad_inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_inputs.sh $<TARGET_FILE:dem>)
set_tests_properties(regression_bad_inputs PROPERTIES
  LABELS regression
  TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Bad checkpoints (invariant 5): zero bytes, truncated, not HDF5, foreign, wrong schema,
# incomplete, another case, missing group or dataset, short, wrong type or shape, bad ids, another
# stage, walls or config: each refused with exit 2 and its message, the run folder untouched.
add_test(NAME regression_bad_checkpoints
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_checkpoints.sh $<TARGET_FILE:dem>)
set_tests_properties(regression_bad_checkpoints PROPERTIES
  LABELS regression
  TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The triaxial mini case (cases/triaxial/mini.toml, one rank, ~40 s): servo confinement at 50 kPa,
# clump replacement, loading-unloading; check_triaxial.py asserts the physics and a 10% band
# around the recorded elastic modulus, and the Fig 4 plot script runs on its output.
add_test(NAME regression_triaxial_mini
         COMMAND bash -c "rm -rf triaxial_mini && $<TARGET_FILE:dem> run ${PROJECT_SOURCE_DIR}/cases/triaxial/mini.toml --out triaxial_mini --quiet && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_triaxial.py triaxial_mini && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/triaxial/plot_triaxial.py triaxial_mini/fig4.png triaxial_mini")
set_tests_properties(regression_triaxial_mini PROPERTIES
  LABELS regression
  TIMEOUT 600
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The direct shear mini case (cases/direct_shear/mini_spheres.toml, one rank, ~1 min): three split
# boxes at 25, 50, 75 kPa sheared 20 mm; check_direct_shear.py asserts the physics, the fabric
# and a band around the recorded peak friction angle; the Fig 6-7 and fabric plots and the
# run comparison (compare_runs.py, the run against itself) run on it.
add_test(NAME regression_direct_shear_mini
         COMMAND bash -c "rm -rf direct_shear_mini && $<TARGET_FILE:dem> run ${PROJECT_SOURCE_DIR}/cases/direct_shear/mini_spheres.toml --out direct_shear_mini --quiet && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_direct_shear.py direct_shear_mini && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/direct_shear/plot_direct_shear.py direct_shear_mini/plot direct_shear_mini && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/docs/tools/plot_fabric.py direct_shear_mini/summary.json direct_shear_mini/fabric.png && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/direct_shear/compare_runs.py direct_shear_mini direct_shear_mini/summary.json | grep -q 'lower_75 .* +0.0 % .* +0.0 %'")
set_tests_properties(regression_direct_shear_mini PROPERTIES
  LABELS regression
  TIMEOUT 600
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The footing mini case (cases/footing/mini.toml): undercompaction layers, a geogrid sheet, the
# footing loaded; physics and report checks, the sheet's bonds carrying the force of their stretch
# from the sheet's first checkpoint to the last (sheet_bonds.py: every checkpoint kept), and the
# Fig 14-18 plots.
add_test(NAME regression_footing_mini
         COMMAND bash -c "rm -rf footing_mini && $<TARGET_FILE:dem> run ${PROJECT_SOURCE_DIR}/cases/footing/mini.toml --out footing_mini --quiet --set output.checkpoint_keep=1000 && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_footing.py footing_mini && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/footing/sheet_bonds.py ${PROJECT_SOURCE_DIR}/cases/footing/mini.toml footing_mini && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/footing/plot_footing.py footing_mini/plot footing_mini && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/footing/plot_sections.py footing_mini/plot footing_mini --depth 0.15 && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/footing/bed_profile.py footing_mini/checkpoints/$(cat footing_mini/checkpoints/latest) --layers 3 --png footing_mini/plot_profile.png && ls footing_mini/plot_fig14.png footing_mini/plot_fig15.png footing_mini/plot_fig16.png footing_mini/plot_fig17.png footing_mini/plot_fig18.png footing_mini/plot_profile.png")
set_tests_properties(regression_footing_mini PROPERTIES
  LABELS regression
  TIMEOUT 900
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The maintained-load footing test (cases/footing/ladder_check.toml, ~20 s a run): loads held
# until the footing rests, the run ended by the plunge; a restart of the finished run runs nothing
# more, and a 2-rank run stopped in the middle of the first load and of the plunge, and restarted
# each time, ends the same.
add_test(NAME regression_footing_ladder_np1_np2
         COMMAND bash -c "set -e; rm -rf ladder ladder_restart ladder_np2; D=$<TARGET_FILE:dem>; C=${PROJECT_SOURCE_DIR}/cases/footing/ladder_check.toml; $D run $C --out ladder --quiet; cp -r ladder ladder_restart; $D run $C --out ladder_restart --restart latest --quiet; read S1 S2 <<< $(/usr/bin/python3 -c \"import json; s = json.load(open('ladder/summary.json')); st = s['stages']; k = [x['name'] for x in st].index('load_10kPa'); print(sum(x['steps'] for x in st[:k]) + st[k]['steps'] // 2, s['steps'] - st[-1]['steps'] // 2)\"); mpirun -np 2 --oversubscribe $D run $C --out ladder_np2 --quiet --stop-at-step $S1; mpirun -np 2 --oversubscribe $D run $C --out ladder_np2 --restart latest --quiet --stop-at-step $S2; mpirun -np 2 --oversubscribe $D run $C --out ladder_np2 --restart latest --quiet; /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_ladder.py ladder ladder_restart ladder_np2; /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/footing/plot_ladder.py ladder/plot_ladder.png ladder; ls ladder/plot_ladder.png")
set_tests_properties(regression_footing_ladder_np1_np2 PROPERTIES
  LABELS regression
  TIMEOUT 600
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The calibration driver's search (cases/calibration/calibrate.py) against a stand-in model with
# known answers: targets met within tolerance, exit 3 when unreachable, 2 on bad arguments.
add_test(NAME regression_calibrate_search
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/check_calibrate.sh)
set_tests_properties(regression_calibrate_search PROPERTIES LABELS regression TIMEOUT 120)

# The bed's porosity profile and coordination (cases/footing/bed_profile.py) on a lattice whose
# answers are known (porosity 1 - pi/6 per slab, Z = 5).
add_test(NAME regression_bed_profile
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bed_profile.py)
set_tests_properties(regression_bed_profile PROPERTIES LABELS regression TIMEOUT 120)

# Terzaghi's square-footing capacity (cases/footing/bearing_capacity.py), which the footing report
# compares the ladders with: N_q and N_gamma against the textbook tables, bad inputs refused.
add_test(NAME regression_bearing_capacity
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bearing_capacity.py)
set_tests_properties(regression_bearing_capacity PROPERTIES LABELS regression TIMEOUT 60)

# `dem run --step-trace` on 2 ranks (the bad-input control case, a few steps): one file per rank
# whose rows are the run's steps and whose column sums are the summary's timers; the analysis
# script bench/scaling/step_trace.py reads it.
add_test(NAME regression_step_trace_np2
         COMMAND bash -c "set -e; rm -rf step_trace; mpirun -np 2 --oversubscribe $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/good.toml --out step_trace --quiet --step-trace; /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_step_trace.py step_trace 2; /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/scaling/step_trace.py step_trace | grep -q lockstep")
set_tests_properties(regression_step_trace_np2 PROPERTIES
  LABELS regression
  TIMEOUT 120
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The shipped cases: every config under cases/ passes `dem check`, and the case builders
# (cases/*/make_case.py) reproduce the committed configs and meshes (check_shipped_cases.sh).
add_test(NAME regression_shipped_cases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_shipped_cases.sh $<TARGET_FILE:dem> ${PROJECT_SOURCE_DIR})
set_tests_properties(regression_shipped_cases PROPERTIES
  LABELS regression
  TIMEOUT 300
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
