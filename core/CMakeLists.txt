# core/: the physics and data model. Eigen only: no MPI, HDF5 or METIS (DESIGN.md).
file(GLOB DEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_core STATIC ${DEM_CORE_SOURCES})
target_include_directories(dem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dem_core PUBLIC Eigen3::Eigen)
