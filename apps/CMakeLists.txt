add_executable(mcpl
  mcpl/main.cpp
  mcpl/cmd_example.cpp
  mcpl/cmd_objects.cpp
  mcpl/cmd_dataset.cpp
  mcpl/cmd_configure.cpp
  mcpl/cmd_run.cpp
  mcpl/cmd_eval.cpp
  mcpl/cmd_profile.cpp
  mcpl/cmd_fifo_size.cpp
  mcpl/cmd_balance.cpp
  mcpl/cmd_lower.cpp
  mcpl/cmd_graph.cpp
  mcpl/cmd_dse.cpp
  mcpl/cmd_gaze.cpp
  mcpl/cmd_gaze_tune.cpp
  mcpl/cmd_gaze_partition.cpp
  mcpl/cmd_hpe.cpp
  mcpl/cmd_hpe_nodes.cpp
  mcpl/cmd_hpe_show.cpp
  mcpl/gaze_args.cpp
  mcpl/design_args.cpp
  mcpl/output.cpp)
target_include_directories(mcpl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcpl PRIVATE mcpl::io mcpl::runtime mcpl::graph_example mcpl::datagen_tools mcpl::datagen_scenes mcpl::datagen_gaze mcpl::gaze mcpl::hpe mcpl::viz mcpl::pose opencv_imgcodecs CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(mcpl PRIVATE MCPL_VERSION="${PROJECT_VERSION}" MCPL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mcpl_warnings(mcpl)
