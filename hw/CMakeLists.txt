# The HLS side of the project. hw/include holds our own implementation of the Vitis HLS headers
# (ap_int.h, ap_fixed.h): header-only, C++14, so that kernels compile here and with Vitis alike.
add_library(mcpl_hls INTERFACE)
add_library(mcpl::hls ALIAS mcpl_hls)
target_include_directories(mcpl_hls INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
