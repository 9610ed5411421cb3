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
