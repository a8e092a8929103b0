mcpl_test(vision_tests kde_test.cpp alignment_test.cpp)
target_link_libraries(vision_tests PRIVATE mcpl::vision opencv_imgcodecs opencv_imgproc opencv_calib3d)
target_compile_definitions(vision_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
