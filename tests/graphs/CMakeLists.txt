mcpl_test(graph_tests example_test.cpp)
target_link_libraries(graph_tests PRIVATE mcpl::graph_example)
