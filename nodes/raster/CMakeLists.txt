add_library(mcpl_raster INTERFACE)
add_library(mcpl::raster ALIAS mcpl_raster)
# kernels/: the HLS-valid kernels (C++14, lowered by `mcpl lower`); include/: the CPU side.
target_include_directories(mcpl_raster INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_raster INTERFACE Eigen3::Eigen mcpl::geometry mcpl::numeric mcpl::runtime)
