mcpl_test(vision_tests kde_test.cpp)
target_link_libraries(vision_tests PRIVATE mcpl::vision)
