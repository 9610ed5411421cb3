# MPI test programs: own main (MPI_Init + Catch2 session), failures reduced across ranks so every
# rank returns the same code, CHECK between collectives, rank count in the test name.
set(DEM_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=true
    OMPI_MCA_mpi_yield_when_idle=1)

function(dem_mpi_test name source)
  add_executable(${name} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test_main.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE dem_io dem_parallel dem_core Catch2::Catch2)
  foreach(np 1 2 3)
    add_test(NAME ${name}_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                     $<TARGET_FILE:${name}>)
    # PROCESSORS: ctest -j does not run other tests on the cores these ranks use.
    set_tests_properties(${name}_np${np} PROPERTIES TIMEOUT 300 LABELS mpi PROCESSORS ${np}
                         ENVIRONMENT "${DEM_MPI_ENV};DEM_TEST_OUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}_np${np}")
  endforeach()
endfunction()

dem_mpi_test(test_snapshot_writer test_snapshot_writer.cpp)
dem_mpi_test(test_block_partition test_block_partition.cpp)
dem_mpi_test(test_exact_reduction test_exact_reduction.cpp)
dem_mpi_test(test_halo test_halo.cpp)
dem_mpi_test(test_block_work test_block_work.cpp)

# ParaView's own XDMF reader opens the snapshots written by the 2-rank run (Debian paraview).
find_program(PVPYTHON pvpython)
if(PVPYTHON)
  add_test(NAME snapshots_open_in_paraview_np2
           COMMAND ${PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/read_snapshots_paraview.py
                   ${CMAKE_CURRENT_BINARY_DIR}/test_snapshot_writer_np2/series
                   --points 10 --radius-min 0.002 --radius-max 0.004 --times 2)
  set_tests_properties(snapshots_open_in_paraview_np2 PROPERTIES TIMEOUT 120 LABELS mpi
                       DEPENDS test_snapshot_writer_np2)
else()
  message(STATUS "pvpython not found: the ParaView reader test is skipped (scripts/install_deps.sh --paraview)")
endif()

# Contacts, bonds and walls written by the 3-rank run (ranks without some kinds) open in
# ParaView's XDMF reader with the point and cell counts the files hold, at every step.
if(PVPYTHON)
  add_test(NAME snapshot_kinds_open_in_paraview_np3
           COMMAND ${PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_snapshot_kinds_paraview.py
                   ${CMAKE_CURRENT_BINARY_DIR}/test_snapshot_writer_np3/kinds
                   --require contacts bonds walls)
  set_tests_properties(snapshot_kinds_open_in_paraview_np3 PROPERTIES TIMEOUT 120 LABELS mpi
                       DEPENDS test_snapshot_writer_np3)
endif()
