# The pose-estimation graphs (NBP, rigid PF, part-based PF), their configuration files, the
# problem they solve, the streamed and the fused estimators, and what a run reports.
add_library(mcpl_pose src/config.cpp src/problem.cpp src/draws.cpp src/messages.cpp src/fused.cpp src/graph.cpp src/report.cpp src/claims.cpp
            src/lower_region.cpp src/lower_check.cpp src/lower_project.cpp src/hw_pricing.cpp src/hw_resources.cpp src/record.cpp src/numeric.cpp
            src/dse.cpp src/dse_pick.cpp src/dse_output.cpp)
add_library(mcpl::pose ALIAS mcpl_pose)
target_include_directories(mcpl_pose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_pose PRIVATE mcpl::io)
target_link_libraries(mcpl_pose PUBLIC mcpl::hw_lower mcpl::hw_model mcpl::runtime mcpl::model mcpl::nbp mcpl::raster mcpl::scene mcpl::metrics mcpl::viz nlohmann_json::nlohmann_json TBB::tbb
                      PRIVATE yaml-cpp opencv_imgcodecs)
mcpl_warnings(mcpl_pose)
