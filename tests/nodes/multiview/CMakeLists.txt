mcpl_test(multiview_tests camera_test.cpp triangulation_test.cpp association_test.cpp)
target_link_libraries(multiview_tests PRIVATE mcpl::multiview)
