# Egocentric sequences with ground truth for the gaze pipeline (mcpl gaze sequence).
add_library(mcpl_datagen_gaze src/sequence.cpp)
add_library(mcpl::datagen_gaze ALIAS mcpl_datagen_gaze)
target_include_directories(mcpl_datagen_gaze PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_datagen_gaze PRIVATE mcpl::io opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
mcpl_warnings(mcpl_datagen_gaze)
