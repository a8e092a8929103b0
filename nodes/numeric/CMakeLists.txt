# The number-type layer of the kernels (traits.hpp) and our fixed-point maths
# (fixed_math.hpp): header-only C++14, on the HLS headers of hw/include.
add_library(mcpl_numeric INTERFACE)
add_library(mcpl::numeric ALIAS mcpl_numeric)
target_include_directories(mcpl_numeric INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_numeric INTERFACE mcpl::hls)
