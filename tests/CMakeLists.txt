include(Catch)
# Unit tests: core only, no MPI (DESIGN.md test layers). One executable, one ctest per test case.
file(GLOB DEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB DEM_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(unit_tests ${DEM_UNIT_TESTS} ${DEM_TEST_SUPPORT})
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(unit_tests PRIVATE dem_io dem_core Catch2::Catch2)
catch_discover_tests(unit_tests PROPERTIES TIMEOUT 300 LABELS unit)

add_subdirectory(mpi)
add_subdirectory(regression)
add_subdirectory(verification)
add_subdirectory(equivalence)

# The default case as a chain of >= 3 Slurm jobs on a single-node Slurm that the test sets up
# (cluster/test_chain.sh; root, Debian's slurm-wlm and munge): the final state_hash equals an
# uninterrupted run's. Alone on the machine: it starts daemons and uses both cores.
find_program(SBATCH_EXECUTABLE sbatch)
if(SBATCH_EXECUTABLE)
  add_test(NAME cluster_slurm_job_chain COMMAND bash ${PROJECT_SOURCE_DIR}/cluster/test_chain.sh)
  set_tests_properties(cluster_slurm_job_chain PROPERTIES LABELS cluster TIMEOUT 1500 RUN_SERIAL TRUE
                       ENVIRONMENT "DEM=$<TARGET_FILE:dem>;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
else()
  message(STATUS "sbatch not found: the Slurm job-chain test is skipped (scripts/install_deps.sh --slurm)")
endif()
