# The recognition network of the gaze pipeline (the second seed paper's Fig. 5): the backbone
# from an ONNX file through OpenCV DNN, and our reduction layer, ROI heads and MIL aggregation,
# with their training (the backbone fixed). Host code only: the paper runs these on the ARM
# beside the FPGA's backbone, and so do we (docs/gaze.md).
add_library(mcpl_dnn src/backbone.cpp src/recognition_head.cpp src/head_training.cpp src/movenet.cpp src/person_detector.cpp)
add_library(mcpl::dnn ALIAS mcpl_dnn)
target_include_directories(mcpl_dnn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_dnn PUBLIC opencv_core Eigen3::Eigen PRIVATE mcpl::io opencv_dnn opencv_imgproc opencv_objdetect nlohmann_json::nlohmann_json)
target_compile_definitions(mcpl_dnn PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mcpl_warnings(mcpl_dnn)
