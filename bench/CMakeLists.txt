# runtime_bench: a plain harness (no benchmark library) timing the runtime's hand-off cost,
# the overhead of a chain of pass-through stages, and the speedup of a replicated stage.
#   ./bench/runtime_bench            readable table
#   ./bench/runtime_bench --json     one JSON object on stdout
#   ./bench/runtime_bench --quick    small sizes, a few seconds (CI smoke test)
add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)
mcpl_warnings(runtime_bench)

# raster_bench: the raster core's renders and pixels per second on the six tools' parts, one
# thread, particles scattered around the true pose of the default scenes (measure before
# optimising the hot kernel).
#   ./bench/raster_bench [--json] [--particles N]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(raster_bench raster_bench.cpp)
  target_link_libraries(raster_bench PRIVATE mcpl::raster mcpl::scene mcpl::model mcpl::pose opencv_core nlohmann_json::nlohmann_json)
  target_compile_definitions(raster_bench PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mcpl_warnings(raster_bench)
endif()

# nbp_bench: PMPNBP's time per iteration per tool (graph on 1 and 2 threads, the fused-loop
# baseline), renders per second, scaling with particles and triangles, memory over iterations.
#   ./bench/nbp_bench [--json] [--quick] [--iterations N] [--repeat K] [--particles M]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(nbp_bench nbp_bench.cpp)
  target_link_libraries(nbp_bench PRIVATE mcpl::pose nlohmann_json::nlohmann_json)
  target_compile_definitions(nbp_bench PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mcpl_warnings(nbp_bench)
endif()

# hw_calibration: the hardware model's free constants fitted to the first paper's times, and its
# predictions for what the fit did not see (docs/hardware-model.md).
#   ./bench/hw_calibration [--json] [--iterations N] [--particles M]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(hw_calibration hw_calibration.cpp)
  target_link_libraries(hw_calibration PRIVATE mcpl::pose nlohmann_json::nlohmann_json)
  target_compile_definitions(hw_calibration PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mcpl_warnings(hw_calibration)
endif()

# kde_bench: the gaze KDE's exact peak in bounded time against the paper's full search.
#   ./bench/kde_bench [--json] [--cases N]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(kde_bench kde_bench.cpp)
  target_link_libraries(kde_bench PRIVATE mcpl::vision nlohmann_json::nlohmann_json)
  mcpl_warnings(kde_bench)
endif()

# gaze_bench: the gaze pipeline's throughput on 1 and 2 threads, its latency fed at 25 fps, each
# stage's time beside the second seed paper's Table 9, and the KDE's worst case.
#   ./bench/gaze_bench [--json] [--frames N] [--seed S] [--channels CH] [--backbone F]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(gaze_bench gaze_bench.cpp)
  target_link_libraries(gaze_bench PRIVATE mcpl::gaze mcpl::datagen_gaze nlohmann_json::nlohmann_json)
  mcpl_warnings(gaze_bench)
endif()

# hpe_bench: the multi-camera pose master's accuracy on the Panoptic truth and its time per
# frame set, and the camera graph's frame rates on a recording (docs/hpe.md).
#   ./bench/hpe_bench [--json] [--panoptic DIR] [--cameras N] [--repeats K] [--images VIDEO|DIR] [--frames N] [--detect-every N] [--no-camera]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(hpe_bench hpe_bench.cpp)
  target_link_libraries(hpe_bench PRIVATE mcpl::hpe nlohmann_json::nlohmann_json)
  target_compile_definitions(hpe_bench PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mcpl_warnings(hpe_bench)
endif()

# soak_bench: NBP on the clamp for 1000 iterations: resident memory flat, no drift in time.
#   ./bench/soak_bench [--json] [--iterations N] [--object NAME] [--particles M]
if(NOT MCPL_RUNTIME_ONLY)
  add_executable(soak_bench soak_bench.cpp)
  target_link_libraries(soak_bench PRIVATE mcpl::pose nlohmann_json::nlohmann_json)
  target_compile_definitions(soak_bench PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mcpl_warnings(soak_bench)
endif()
