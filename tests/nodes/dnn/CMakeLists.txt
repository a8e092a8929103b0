mcpl_test(dnn_tests recognition_head_test.cpp training_test.cpp backbone_test.cpp movenet_test.cpp)
target_link_libraries(dnn_tests PRIVATE mcpl::dnn opencv_imgcodecs opencv_imgproc opencv_videoio)
target_compile_definitions(dnn_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
