# parallel/: the only module that calls MPI or METIS; implements core's Halo and Collectives.
file(GLOB DEM_PARALLEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_parallel STATIC ${DEM_PARALLEL_SOURCES})
target_link_libraries(dem_parallel PUBLIC dem_core MPI::MPI_CXX metis_lib)
