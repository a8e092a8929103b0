mcpl_test(graph_tests example_test.cpp)
target_link_libraries(graph_tests PRIVATE mcpl::graph_example)

mcpl_test(pose_config_tests pose/config_test.cpp)
target_link_libraries(pose_config_tests PRIVATE mcpl::pose)
target_compile_definitions(pose_config_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

mcpl_test(pose_estimator_tests pose/estimator_test.cpp)
target_link_libraries(pose_estimator_tests PRIVATE mcpl::pose opencv_imgproc)
target_compile_definitions(pose_estimator_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

mcpl_test(pose_accuracy_tests pose/accuracy_test.cpp)
target_link_libraries(pose_accuracy_tests PRIVATE mcpl::pose)
target_compile_definitions(pose_accuracy_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(MCPL_SANITIZE OR MCPL_TSAN)
  # The emulated fixed point is about 30 times slower than double, and the sanitizers slow it
  # again: the sanitizer trees run it on one tool (the Release tree on all six).
  target_compile_definitions(pose_accuracy_tests PRIVATE MCPL_FIXED_ON_ONE_TOOL)
endif()

mcpl_test(gaze_tests gaze/gaze_file_test.cpp gaze/pipeline_test.cpp gaze/lower_partition_test.cpp)
target_link_libraries(gaze_tests PRIVATE mcpl::gaze mcpl::datagen_gaze nlohmann_json::nlohmann_json)
target_compile_definitions(gaze_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

mcpl_test(hpe_tests hpe/truth_test.cpp hpe/detections_master_test.cpp hpe/frame_sets_test.cpp hpe/dds_messages_test.cpp hpe/camera_graph_test.cpp hpe/keypoint_tracker_test.cpp)
target_link_libraries(hpe_tests PRIVATE mcpl::hpe)
target_include_directories(hpe_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/nodes/multiview)  # rig.hpp
