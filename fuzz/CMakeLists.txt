# Fuzz targets (clang's libFuzzer): -DMCPL_FUZZ=ON with clang, as scripts/fuzz.sh configures it.
# Every target is fuzz/<name>.cpp, a function over one input (harness.hpp) made libFuzzer's entry
# point here; tests/fuzz replays the kept inputs through the same functions in the ordinary
# trees. The whole tree is compiled with -fsanitize=fuzzer-no-link (coverage) and ASan + UBSan
# (cmake/Sanitizers.cmake under MCPL_FUZZ); only the targets link the fuzzer's main.
function(mcpl_fuzz_target name)
  add_executable(fuzz_${name} ${name}.cpp ${ARGN})
  target_compile_definitions(fuzz_${name} PRIVATE MCPL_FUZZ_ENTRY)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  mcpl_warnings(fuzz_${name})
endfunction()

mcpl_fuzz_target(urdf)
target_link_libraries(fuzz_urdf PRIVATE mcpl::model)
mcpl_fuzz_target(mesh)
target_link_libraries(fuzz_mesh PRIVATE mcpl::model)
# The design files' reader alone (graphs/pose/src/config.cpp), not the whole pose library.
mcpl_fuzz_target(design_yaml ${PROJECT_SOURCE_DIR}/graphs/pose/src/config.cpp)
target_include_directories(fuzz_design_yaml PRIVATE ${PROJECT_SOURCE_DIR}/graphs/pose/include)
target_link_libraries(fuzz_design_yaml PRIVATE mcpl::model mcpl::io mcpl::nbp mcpl::raster mcpl::numeric yaml-cpp)
foreach(scene_target toolparts bop depth_png)
  mcpl_fuzz_target(${scene_target})
  target_link_libraries(fuzz_${scene_target} PRIVATE mcpl::scene opencv_core opencv_imgcodecs)
endforeach()
# The recording's CSV readers and the human-pose JSON readers alone, not their whole pipelines
# (which bring the runtime, OpenCV's DNN and DDS).
mcpl_fuzz_target(gaze_csv ${PROJECT_SOURCE_DIR}/graphs/gaze/src/gaze_file.cpp)
target_include_directories(fuzz_gaze_csv PRIVATE ${PROJECT_SOURCE_DIR}/graphs/gaze/include)
mcpl_fuzz_target(calibration)
target_link_libraries(fuzz_calibration PRIVATE mcpl::multiview)
foreach(hpe_target detections panoptic_bodies)
  mcpl_fuzz_target(${hpe_target} ${PROJECT_SOURCE_DIR}/graphs/hpe/src/detections.cpp ${PROJECT_SOURCE_DIR}/graphs/hpe/src/truth.cpp)
  target_include_directories(fuzz_${hpe_target} PRIVATE ${PROJECT_SOURCE_DIR}/graphs/hpe/include)
  target_link_libraries(fuzz_${hpe_target} PRIVATE mcpl::multiview mcpl::io nlohmann_json::nlohmann_json)
endforeach()
mcpl_fuzz_target(head)
target_link_libraries(fuzz_head PRIVATE mcpl::dnn)
