# The inputs fuzzing found (tests/data/fuzz/<target>/), replayed through the fuzz targets'
# functions in the ordinary trees: each must be refused with the reader's message, never crash.
mcpl_test(fuzz_replay_tests replay_test.cpp
  ${PROJECT_SOURCE_DIR}/fuzz/urdf.cpp ${PROJECT_SOURCE_DIR}/fuzz/mesh.cpp ${PROJECT_SOURCE_DIR}/fuzz/design_yaml.cpp
  ${PROJECT_SOURCE_DIR}/graphs/pose/src/config.cpp)
target_include_directories(fuzz_replay_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz ${PROJECT_SOURCE_DIR}/graphs/pose/include)
target_link_libraries(fuzz_replay_tests PRIVATE mcpl::model mcpl::io mcpl::nbp mcpl::raster mcpl::numeric yaml-cpp)
target_compile_definitions(fuzz_replay_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
