# io/: config reader, meshes, CSV/JSON outputs, HDF5 snapshots and checkpoints.
find_package(ZLIB REQUIRED)
file(GLOB DEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_io STATIC ${DEM_IO_SOURCES})
target_include_directories(dem_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem_io PUBLIC dem_core dem_parallel ${HDF5_C_LIBRARIES}
                      ZLIB::ZLIB tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
# The code version recorded in checkpoints: the project version and the commit it was built from.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
                OUTPUT_VARIABLE DEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DEM_GIT_COMMIT)
  set(DEM_GIT_COMMIT "unknown commit")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_writer.cpp PROPERTIES
  COMPILE_DEFINITIONS "DEM_CODE_VERSION=\"${PROJECT_VERSION} (${DEM_GIT_COMMIT})\"")
