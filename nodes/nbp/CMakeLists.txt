# PMPNBP's units.
#   kernels/  the HLS-valid kernels (C++14): pairwise potential, samplers, pairwise cores and
#             adder tree, resampler and belief update;
#   include/  the CPU side: joint models from the URDF, the initialisation from the mask.
add_library(mcpl_nbp INTERFACE)
add_library(mcpl::nbp ALIAS mcpl_nbp)
target_include_directories(mcpl_nbp INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_nbp INTERFACE mcpl::geometry mcpl::numeric mcpl::model mcpl::raster)
