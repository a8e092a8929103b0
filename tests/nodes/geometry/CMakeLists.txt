mcpl_test(geometry_tests
  linalg_test.cpp
  quat_test.cpp
  dual_quat_test.cpp
  sclerp_test.cpp
  random_test.cpp
  number_type_test.cpp)
target_link_libraries(geometry_tests PRIVATE mcpl::geometry Eigen3::Eigen)
# mcpl::Rng is header-only: the tests use the runtime's header, not its library.
target_include_directories(geometry_tests PRIVATE $<TARGET_PROPERTY:mcpl_runtime,INTERFACE_INCLUDE_DIRECTORIES>)
