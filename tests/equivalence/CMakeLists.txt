# Equivalence: bitwise-identical results for any rank count and partition (DESIGN.md invariant 2),
# and for a run stopped at a checkpoint and restarted, on the same or another rank count
# (invariant 3): "NP1>NP2@K" stops at step K on NP1 ranks and continues on NP2.
set(DEM_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=true
    OMPI_MCA_mpi_yield_when_idle=1)

# The README's default case, shortened: 1 rank versus 2 ranks (the two-rank smoke test); two
# stages, restarted in the first (1 -> 2 ranks) and in the second (2 -> 2).
add_test(NAME equivalence_default_case_np1_vs_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${PROJECT_SOURCE_DIR}/cases/settling_bed/mini.toml 1 2 1>2@9000 2>2@26500 --
                 --set stages.pour.max_time=0.5 --set stages.settle.max_time=0.1
                 --set output.snapshot_interval=5000)
# 5,000 spheres, gravity, plane walls, two moving walls: 1, 2 and 3 ranks, METIS and forced
# slab partitions, with migrations, rebalancing and moving contacts; restarted while the walls
# move (2 -> 1) and at the last step of the first stage (2 -> 3).
add_test(NAME equivalence_ranks_and_partitions_np1_np2_np3
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/moving_wall_5k.toml 1 2 3 2:slabs:z 3:slabs:x
                 2>1@4000 2>3@10000)
# 567 spheres replaced by bubble-packed angular clumps (random orientations), cycled without
# friction and gravity, then settled: 1, 2, 3 ranks, METIS and slabs.
add_test(NAME equivalence_clump_bed_np1_np2_np3
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/clump_bed.toml 1 2 3 2:slabs:z 3:slabs:x
                 2>2@1000 1>2@6000)
# A geogrid sheet (parallel bonds) pulled apart under falling spheres, bonds breaking: bonds
# spanning ranks, migrating with their bodies; 3:time re-partitions on measured time at nearly
# every rebuild.
add_test(NAME equivalence_bonded_sheet_np1_np2_np3
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bonded_sheet.toml 1 2 3 2:slabs:x 3:slabs:y 3:time
                 1>2@2500 2>3@4000)
set_tests_properties(equivalence_default_case_np1_vs_np2 equivalence_ranks_and_partitions_np1_np2_np3
                     equivalence_clump_bed_np1_np2_np3 equivalence_bonded_sheet_np1_np2_np3
                     PROPERTIES TIMEOUT 900 LABELS equivalence PROCESSORS 3 ENVIRONMENT "${DEM_MPI_ENV}")

# Crash safety: the default case killed with SIGKILL 20 times (some inside a checkpoint write),
# each time continued from the newest complete checkpoint on 1 or 2 ranks: the final state_hash
# and series.csv equal the uninterrupted run's.
add_test(NAME equivalence_crash_safety_20_kills
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_crash_safety.sh $<TARGET_FILE:dem> 20 1)
set_tests_properties(equivalence_crash_safety_20_kills PROPERTIES
                     TIMEOUT 900 LABELS equivalence PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")

# SIGUSR1 to mpirun, SIGTERM to a rank, and --walltime each checkpoint and exit 0; the restart
# on another rank count ends with the uninterrupted state_hash.
add_test(NAME equivalence_signals_and_walltime
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_signals.sh $<TARGET_FILE:dem>)
set_tests_properties(equivalence_signals_and_walltime PROPERTIES
                     TIMEOUT 900 LABELS equivalence PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")

# A checkpoint's content does not depend on the rank count that wrote it: the bonded sheet
# stopped at step 2500 on 1 and on 3 ranks gives the same datasets bit for bit. The stopped job
# prints how to continue and its own timer table (over the 3 ranks). The checkpoint names the
# code that wrote it (check_code_version.py).
add_test(NAME equivalence_checkpoint_file_np1_vs_np3
         COMMAND bash -c "set -e; w=$(mktemp -d); trap 'rm -rf $w' EXIT; \
for np in 1 3; do mpirun --oversubscribe -np $np $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/bonded_sheet.toml \
--out $w/np$np --stop-at-step 2500 > $w/np$np.log; done; \
grep -q 'restart latest' $w/np3.log; grep -Eq '^bond_forces +[0-9.]+ +[0-9.]+ +[0-9.]+$' $w/np3.log; \
/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_code_version.py $w/np1/checkpoints/checkpoint_000000002500.h5 \
${CMAKE_BINARY_DIR}/generated/dem_version.hpp ${PROJECT_SOURCE_DIR}; \
/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_checkpoints.py \
$w/np1/checkpoints/checkpoint_000000002500.h5 $w/np3/checkpoints/checkpoint_000000002500.h5")
set_tests_properties(equivalence_checkpoint_file_np1_vs_np3 PROPERTIES
                     TIMEOUT 300 LABELS equivalence PROCESSORS 3 ENVIRONMENT "${DEM_MPI_ENV}")

# Servo walls on 1 and 2 ranks, and restarted while the servos drive the plate and the cylinder
# (their state is the walls' velocities in the checkpoint): the same bits.
add_test(NAME equivalence_servo_walls_np1_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${PROJECT_SOURCE_DIR}/tests/verification/servo_confine.toml 1 2 2>1@40000)
set_tests_properties(equivalence_servo_walls_np1_np2 PROPERTIES
                     TIMEOUT 900 LABELS equivalence PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")

# The direct shear mini case cut short (a short pour, the shear to about 1 mm): sliding mesh
# boxes with a ramped velocity, servo platens on a shrinking area, the fabric records and the
# report give the same bits on 1 and 2 ranks and across a restart in the middle of the shear.
add_test(NAME equivalence_direct_shear_np1_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${PROJECT_SOURCE_DIR}/cases/direct_shear/mini_spheres.toml 1 2 2>1@27000 --
                 --set stages.pour.max_time=0.12 --set stages.consolidate.max_time=0.02
                 --set stages.settle_spheres.max_time=0.01 --set stages.shear.max_time=0.02
                 --set report.fabric_at_mm=[0.0,0.3])
set_tests_properties(equivalence_direct_shear_np1_np2 PROPERTIES
                     TIMEOUT 900 LABELS equivalence PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")

# The footing mini case, shortened: layers and a geogrid sheet entering the run at their stages
# (put in on rank 0, migrated to their owners), platens switched on and off, the footing stopped
# by its pressure, and the footing report's poses; on 1 and 2 ranks, restarted in the middle of a
# layer's compaction (1 -> 2) and of the loading (2 -> 1).
add_test(NAME equivalence_footing_np1_np2
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem>
                 ${PROJECT_SOURCE_DIR}/cases/footing/mini.toml 1 2 1>2@15000 2>1@45500 --
                 --set stages.relax_1.max_time=0.005 --set stages.relax_2.max_time=0.005
                 --set stages.relax_3.max_time=0.005 --set stages.grid_1.max_time=0.005
                 --set stages.compact.max_time=0.005 --set stages.friction_on.max_time=0.005
                 --set stages.load.max_time=0.01)
set_tests_properties(equivalence_footing_np1_np2 PROPERTIES
                     TIMEOUT 900 LABELS equivalence PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")

# Density scaling switched by stages (mass_scale 1 -> 100 -> 1 on the sheet): the time step
# follows the sheet's inertia in each stage; the same bits on 1 and 2 ranks, restarted in the scaled stage (1 -> 2) and at the boundary of its
# start (2 -> 1), where the restart must find the first stage's masses in the checkpoint.
add_test(NAME equivalence_mass_scale_stages_np1_np2
         COMMAND bash -c "set -e; bash ${CMAKE_CURRENT_SOURCE_DIR}/check_equivalence.sh $<TARGET_FILE:dem> \
${CMAKE_CURRENT_SOURCE_DIR}/mass_scale_stages.toml 1 2 '1>2@2200' '2>1@1500'; w=$(mktemp -d); trap 'rm -rf $w' EXIT; \
$<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/mass_scale_stages.toml --out $w/run --quiet; \
/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mass_scale_stages.py $w/run")
set_tests_properties(equivalence_mass_scale_stages_np1_np2 PROPERTIES
                     TIMEOUT 300 LABELS equivalence PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")
