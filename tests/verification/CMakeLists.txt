# Verification: whole runs of the dem executable checked against physical expectations and
# against themselves.
set(DEM_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=true
    OMPI_MCA_mpi_yield_when_idle=1)

add_test(NAME verification_settle_5k
         COMMAND bash -c "$<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/settle_5k.toml --out settle_5k --quiet && python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_settle.py settle_5k/summary.json 0.0085")
set_tests_properties(verification_settle_5k PROPERTIES TIMEOUT 900 LABELS verification
                     ENVIRONMENT "${DEM_MPI_ENV}")

# A bonded chain pulled by clamps: the tensile report gives the chain's axial stiffness.
add_test(NAME verification_bonded_chain_tensile
         COMMAND bash -c "$<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/bonded_chain_pull.toml --out bonded_chain --quiet && python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_bonded_chain.py bonded_chain/summary.json")
set_tests_properties(verification_bonded_chain_tensile PROPERTIES TIMEOUT 300 LABELS verification
                     ENVIRONMENT "${DEM_MPI_ENV}")

add_test(NAME verification_same_run_twice
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_same_run.sh $<TARGET_FILE:dem>
                 ${PROJECT_SOURCE_DIR}/cases/settling_bed/mini.toml
                 --set stages.pour.max_time=0.3 --set stages.settle.max_time=0.1
                 --set output.snapshot_interval=2000)
set_tests_properties(verification_same_run_twice PROPERTIES TIMEOUT 600 LABELS verification
                     ENVIRONMENT "${DEM_MPI_ENV}")

# The snapshots of a real run open in ParaView's own XDMF reader (Debian paraview).
find_program(PVPYTHON pvpython)
if(PVPYTHON)
  add_test(NAME verification_snapshots_paraview
           COMMAND bash -c "$<TARGET_FILE:dem> run ${PROJECT_SOURCE_DIR}/cases/settling_bed/mini.toml --out snapshots_run --quiet --set stages.pour.max_time=0.05 --set stages.settle.max_time=0.01 --set output.snapshot_interval=1000 && ${PVPYTHON} ${PROJECT_SOURCE_DIR}/tests/mpi/read_snapshots_paraview.py snapshots_run --points 2000 --radius-min 0.0085 --radius-max 0.0085")
  set_tests_properties(verification_snapshots_paraview PROPERTIES TIMEOUT 300 LABELS verification
                       ENVIRONMENT "${DEM_MPI_ENV}")
endif()

# Contacts, bonds and walls of a real 2-rank run: every kind opens in ParaView's own reader with
# the counts the files hold (and summary.json's contact and bond counts at the last step), and
# docs/tools/render_snapshot.py renders it to a picture that is not blank.
if(PVPYTHON)
  add_test(NAME verification_snapshot_kinds_paraview_np2
           COMMAND bash -c "rm -rf snapshot_scene && ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_scene.toml --out snapshot_scene --quiet && ${PVPYTHON} ${PROJECT_SOURCE_DIR}/tests/mpi/check_snapshot_kinds_paraview.py snapshot_scene --require contacts bonds walls --summary snapshot_scene/summary.json")
  set_tests_properties(verification_snapshot_kinds_paraview_np2 PROPERTIES TIMEOUT 300
                       LABELS verification PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}"
                       FIXTURES_SETUP snapshot_scene)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME verification_snapshot_render_np2
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_render.sh ${XVFB_RUN} ${PVPYTHON}
                     ${PROJECT_SOURCE_DIR} snapshot_scene snapshot_scene.png)
    # A random first display number: `xvfb-run -a` started at the same moment elsewhere on the
    # machine picks the same free display and one of the two loses the X server.
    set_tests_properties(verification_snapshot_render_np2 PROPERTIES TIMEOUT 300
                         LABELS verification FIXTURES_REQUIRED snapshot_scene
                         RESOURCE_LOCK xvfb)
  else()
    message(STATUS "xvfb-run not found: the snapshot rendering test is skipped")
  endif()
endif()

# Servo walls (MODELS.md d.1): a plate and a cylinder hold 20 kPa each within 1%, without swings.
add_test(NAME verification_servo_walls_np2
         COMMAND bash -c "mpirun --oversubscribe -np 2 $<TARGET_FILE:dem> run ${CMAKE_CURRENT_SOURCE_DIR}/servo_confine.toml --out servo_confine --quiet && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_servo.py servo_confine")
set_tests_properties(verification_servo_walls_np2 PROPERTIES TIMEOUT 600 LABELS verification
                     PROCESSORS 2 ENVIRONMENT "${DEM_MPI_ENV}")
