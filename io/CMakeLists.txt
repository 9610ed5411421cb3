# io/: config reader, meshes, CSV/JSON outputs, HDF5 snapshots (and later checkpoints).
find_package(ZLIB REQUIRED)
file(GLOB DEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_io STATIC ${DEM_IO_SOURCES})
target_include_directories(dem_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem_io PUBLIC dem_core dem_parallel ${HDF5_C_LIBRARIES}
                      ZLIB::ZLIB tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
