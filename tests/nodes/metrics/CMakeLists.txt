# As mcpl_test() (tests/CMakeLists.txt), with the cases prefixed "metrics." so that
# `ctest -R metrics` selects this suite.
add_executable(metrics_tests surface_test.cpp symmetry_test.cpp discrete_symmetry_test.cpp errors_test.cpp)
target_link_libraries(metrics_tests PRIVATE mcpl::metrics GTest::gtest GTest::gtest_main)
target_compile_definitions(metrics_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mcpl_warnings(metrics_tests)
gtest_discover_tests(metrics_tests TEST_PREFIX metrics. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
