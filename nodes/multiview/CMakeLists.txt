# Multi-camera geometry of the human-pose pipeline (the third seed paper, Chapter 3.4): camera
# models with lens distortion, calibration files, the skeletons' joints, triangulation (linear,
# weighted, RANSAC over cameras) and the association of people across views. Host code (Eigen).
add_library(mcpl_multiview src/camera.cpp src/calibration.cpp src/skeleton.cpp src/triangulation.cpp src/association.cpp src/reconstruction.cpp)
add_library(mcpl::multiview ALIAS mcpl_multiview)
target_include_directories(mcpl_multiview PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_multiview PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
mcpl_warnings(mcpl_multiview)
