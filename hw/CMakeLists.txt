# The HLS side of the project. hw/include holds our own implementation of the Vitis HLS headers
# (ap_int.h, ap_fixed.h): header-only, C++14, so that kernels compile here and with Vitis alike.
add_library(mcpl_hls INTERFACE)
add_library(mcpl::hls ALIAS mcpl_hls)
target_include_directories(mcpl_hls INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The simulation runtime of our hls_stream.h (both modes, the deadlock check): what a
# C-simulated project links besides its own sources.
add_library(mcpl_hls_sim STATIC sim/hls_sim.cpp)
add_library(mcpl::hls_sim ALIAS mcpl_hls_sim)
target_link_libraries(mcpl_hls_sim PUBLIC mcpl_hls Threads::Threads)
mcpl_warnings(mcpl_hls_sim)

# The lowering's graph-independent half: a dataflow region as data, the canonical form's rules,
# the top function's text, the project's folder and shared files, the recording's writer.
add_library(mcpl_hw_lower STATIC lower/src/dataflow.cpp lower/src/project.cpp)
add_library(mcpl::hw_lower ALIAS mcpl_hw_lower)
target_include_directories(mcpl_hw_lower PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lower/include)
target_link_libraries(mcpl_hw_lower PUBLIC nlohmann_json::nlohmann_json)
mcpl_warnings(mcpl_hw_lower)

# The hardware model: the device, the replay of a CPU run's record in the FPGA's cycles
# (docs/hardware-model.md).
add_library(mcpl_hw_model STATIC model/src/device.cpp model/src/timing.cpp)
add_library(mcpl::hw_model ALIAS mcpl_hw_model)
target_include_directories(mcpl_hw_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/model/include)
target_link_libraries(mcpl_hw_model PUBLIC mcpl::runtime)
mcpl_warnings(mcpl_hw_model)
