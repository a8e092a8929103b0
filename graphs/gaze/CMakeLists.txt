# The gaze-driven object recognition pipeline (the second seed paper): its inputs (video, gaze
# file), its stages as processes of the runtime, and what a run reports.
add_library(mcpl_gaze src/gaze_file.cpp src/kernels.cpp src/lower.cpp src/partition.cpp src/pipeline.cpp src/evaluate.cpp src/train.cpp src/picture.cpp)
add_library(mcpl::gaze ALIAS mcpl_gaze)
target_include_directories(mcpl_gaze PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_gaze PRIVATE mcpl::io)
target_link_libraries(mcpl_gaze PUBLIC mcpl::vision mcpl::dnn mcpl::runtime mcpl::hw_lower PRIVATE mcpl::datagen_gaze opencv_imgproc opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json)
target_compile_definitions(mcpl_gaze PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mcpl_warnings(mcpl_gaze)
