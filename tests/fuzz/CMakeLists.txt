# The inputs fuzzing found (tests/data/fuzz/<target>/), replayed through the fuzz targets'
# functions in the ordinary trees: each must be refused with the reader's message, never crash.
set(fuzz_targets urdf mesh design_yaml toolparts bop depth_png gaze_csv calibration detections panoptic_bodies head)
list(TRANSFORM fuzz_targets PREPEND ${PROJECT_SOURCE_DIR}/fuzz/ OUTPUT_VARIABLE fuzz_sources)
list(TRANSFORM fuzz_sources APPEND .cpp)
mcpl_test(fuzz_replay_tests replay_test.cpp ${fuzz_sources} ${PROJECT_SOURCE_DIR}/graphs/pose/src/config.cpp)
target_include_directories(fuzz_replay_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz ${PROJECT_SOURCE_DIR}/graphs/pose/include)
target_link_libraries(fuzz_replay_tests PRIVATE mcpl::model mcpl::io mcpl::nbp mcpl::raster mcpl::numeric yaml-cpp mcpl::scene mcpl::multiview
  mcpl::hpe mcpl::gaze mcpl::dnn opencv_core opencv_imgcodecs)
target_compile_definitions(fuzz_replay_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
