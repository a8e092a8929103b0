mcpl_test(model_tests
  graph_test.cpp
  kinematics_test.cpp
  mesh_test.cpp
  resolve_test.cpp
  errors_test.cpp)
target_link_libraries(model_tests PRIVATE mcpl::model)
# The committed test package (a ROS-style package: package.xml, urdf/, meshes/).
target_compile_definitions(model_tests PRIVATE MCPL_MODEL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
