mcpl_test(scene_tests scene_io_test.cpp)
target_link_libraries(scene_tests PRIVATE mcpl::scene opencv_imgcodecs)
