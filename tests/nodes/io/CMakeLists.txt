mcpl_test(io_tests atomic_file_test.cpp)
target_link_libraries(io_tests PRIVATE mcpl::io opencv_imgcodecs)
