# End-to-end checks of the mcpl program: what a user types, the exit codes, the files.
add_test(NAME cli_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mcpl> ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 300)
add_test(NAME cli_pose_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_pose_test.sh $<TARGET_FILE:mcpl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_pose_out)
set_tests_properties(cli_pose_end_to_end PROPERTIES TIMEOUT 600)
add_test(NAME cli_profile_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_profile_test.sh $<TARGET_FILE:mcpl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_profile_out)
set_tests_properties(cli_profile_end_to_end PROPERTIES TIMEOUT 600)
add_test(NAME cli_fifo_size_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_fifo_size_test.sh $<TARGET_FILE:mcpl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_fifo_size_out)
set_tests_properties(cli_fifo_size_end_to_end PROPERTIES TIMEOUT 600)
