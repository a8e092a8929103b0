# Tests of the data generators (data/tools/) and of the committed data (data/objects/).
mcpl_test(data_tests builders_test.cpp tools_test.cpp)
target_link_libraries(data_tests PRIVATE mcpl::datagen_tools urdfdom::urdfdom_model)
# The committed data is compared with a fresh generation, so the generator and it cannot drift.
target_compile_definitions(data_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET mcpl)
  # End-to-end checks of `mcpl objects`: what a user types, the exit codes, the files.
  add_test(NAME cli_objects COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_objects_test.sh $<TARGET_FILE:mcpl>
                                    ${CMAKE_CURRENT_BINARY_DIR}/cli_objects_out ${PROJECT_SOURCE_DIR}/data/objects)
  set_tests_properties(cli_objects PROPERTIES TIMEOUT 300)
endif()

# The tools through the model loader, and the scene generator.
mcpl_test(scene_generator_tests tools_model_test.cpp scenes_test.cpp depth_noise_test.cpp)
target_link_libraries(scene_generator_tests PRIVATE mcpl::datagen_scenes mcpl::datagen_tools opencv_imgcodecs)
target_compile_definitions(scene_generator_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET mcpl)
  add_test(NAME cli_dataset COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_dataset_test.sh $<TARGET_FILE:mcpl>
                                    ${CMAKE_CURRENT_BINARY_DIR}/cli_dataset_out ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_dataset PROPERTIES TIMEOUT 300)
endif()

# The gaze sequence generator: repeatable, its truth consistent with its homographies, its gaze
# on the target with the stated noise, bad options and missing media refused.
mcpl_test(gaze_sequence_tests gaze_sequence_test.cpp)
target_link_libraries(gaze_sequence_tests PRIVATE mcpl::datagen_gaze mcpl::gaze nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
