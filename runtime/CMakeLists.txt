add_library(mcpl_runtime
  src/channel.cpp
  src/clock.cpp
  src/engine.cpp
  src/errors.cpp
  src/executors.cpp
  src/graph.cpp
  src/process.cpp
  src/profile.cpp
  src/describe.cpp
  src/analysis.cpp
  src/analysis_json.cpp
  src/analysis_text.cpp
  src/occupancy_svg.cpp
  src/fifo_sizing.cpp
  src/balance.cpp
  src/virtual_engine.cpp
  src/record_replicas.cpp)
add_library(mcpl::runtime ALIAS mcpl_runtime)
target_include_directories(mcpl_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_runtime PUBLIC TBB::tbb Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
mcpl_warnings(mcpl_runtime)
