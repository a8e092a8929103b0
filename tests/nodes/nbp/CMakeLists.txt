mcpl_test(nbp_tests pairwise_test.cpp sampling_test.cpp neighbour_test.cpp init_test.cpp belief_test.cpp)
target_link_libraries(nbp_tests PRIVATE mcpl::nbp mcpl::runtime)
target_compile_definitions(nbp_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
