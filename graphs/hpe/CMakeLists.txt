# Multi-camera 3D human pose (the third seed paper): the known skeletons and the metrics, the
# geometry experiment's synthetic views; the camera and master graphs.
add_library(mcpl_hpe src/truth.cpp src/synthetic.cpp src/geometry.cpp src/detections.cpp src/master.cpp src/camera_node.cpp src/camera_graph.cpp src/frame_sets.cpp src/dds_nodes.cpp src/master_graph.cpp src/picture.cpp src/keypoint_tracker.cpp)
add_library(mcpl::hpe ALIAS mcpl_hpe)
target_include_directories(mcpl_hpe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_hpe PUBLIC mcpl::multiview mcpl::dnn mcpl::runtime mcpl::dds PRIVATE mcpl::vision mcpl::io nlohmann_json::nlohmann_json opencv_imgproc opencv_video)
mcpl_warnings(mcpl_hpe)
