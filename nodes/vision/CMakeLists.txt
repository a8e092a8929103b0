# Vision nodes of the gaze pipeline (the second seed paper). kernels/: HLS-valid C++14, lowered by
# `mcpl lower` (the gaze points' KDE and its exact peak in bounded time, the outlier clustering,
# the crop and the 9 proposals); include/ and src/: the CPU side (the alignment: SIFT, FLANN,
# RANSAC homographies, OpenCV) and the frame reader both pipelines share.
add_library(mcpl_vision src/gaze_alignment.cpp src/frame_reader.cpp)
add_library(mcpl::vision ALIAS mcpl_vision)
target_include_directories(mcpl_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_vision PUBLIC mcpl::numeric opencv_core opencv_features2d PRIVATE mcpl::io opencv_calib3d opencv_imgproc opencv_flann opencv_imgcodecs opencv_videoio)
mcpl_warnings(mcpl_vision)
