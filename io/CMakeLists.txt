# io/: config reader, meshes, CSV/JSON outputs, HDF5 snapshots and checkpoints.
find_package(ZLIB REQUIRED)
file(GLOB DEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_io STATIC ${DEM_IO_SOURCES})
target_include_directories(dem_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem_io PUBLIC dem_core dem_parallel ${HDF5_C_LIBRARIES}
                      ZLIB::ZLIB tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
# The code version recorded in checkpoints and summaries: the project version and the commit it
# was built from, renewed at every build (cmake/write_version.cmake).
set(DEM_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/dem_version.hpp)
add_custom_target(dem_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${DEM_VERSION_HEADER}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${DEM_VERSION_HEADER}
  COMMENT "dem version header")
add_dependencies(dem_io dem_version)
target_include_directories(dem_io PUBLIC ${CMAKE_BINARY_DIR}/generated)
