# Vision kernels of the gaze pipeline (the second seed paper): the gaze points' KDE and its exact
# peak in bounded time, the outlier clustering, the crop and the 9 proposals. kernels/: HLS-valid
# C++14, lowered by `mcpl lower`.
add_library(mcpl_vision INTERFACE)
add_library(mcpl::vision ALIAS mcpl_vision)
target_include_directories(mcpl_vision INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/kernels)
target_link_libraries(mcpl_vision INTERFACE mcpl::numeric)
