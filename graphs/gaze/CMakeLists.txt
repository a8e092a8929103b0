# The gaze-driven object recognition pipeline (the second seed paper): its inputs (video, gaze
# file), its stages as processes of the runtime, and what a run reports.
add_library(mcpl_gaze src/gaze_file.cpp)
add_library(mcpl::gaze ALIAS mcpl_gaze)
target_include_directories(mcpl_gaze PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_gaze PUBLIC mcpl::vision mcpl::runtime)
mcpl_warnings(mcpl_gaze)
