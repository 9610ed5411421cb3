# cases/: staged scenarios and the `dem` executable.
file(GLOB DEM_CASES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER DEM_CASES_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(dem_cases STATIC ${DEM_CASES_SOURCES})
target_link_libraries(dem_cases PUBLIC dem_io dem_parallel dem_core CLI11::CLI11)
add_dependencies(dem_cases dem_version)  # summary.cpp includes the generated version header
add_executable(dem main.cpp)
target_link_libraries(dem PRIVATE dem_cases)
set_target_properties(dem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
