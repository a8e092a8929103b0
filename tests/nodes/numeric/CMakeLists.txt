mcpl_test(numeric_tests fixed_math_test.cpp traits_test.cpp)
target_link_libraries(numeric_tests PRIVATE mcpl::numeric)
