mcpl_test(runtime_tests
  channel_test.cpp
  builder_test.cpp
  determinism_test.cpp
  deadlock_test.cpp
  failure_test.cpp
  virtual_time_test.cpp
  record_replicas_test.cpp)
target_link_libraries(runtime_tests PRIVATE mcpl::runtime)

# The profile tests check stall shares against a known rate mismatch: they run alone.
mcpl_test(runtime_profile_tests SERIAL profile_test.cpp)
target_link_libraries(runtime_profile_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)

# The bottleneck analysis on known rate mismatches (timing): alone too.
mcpl_test(runtime_analysis_tests SERIAL analysis_test.cpp)
target_link_libraries(runtime_analysis_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)

# FIFO sizing: the replay and the sizing on hand-made records, recording real runs.
mcpl_test(runtime_fifo_sizing_tests fifo_sizing_test.cpp)
target_link_libraries(runtime_fifo_sizing_tests PRIVATE mcpl::runtime)

# Stream balancing: a pipeline with one slow stage (timing: alone), the search rules on a model.
mcpl_test(runtime_balance_tests SERIAL balance_test.cpp)
target_link_libraries(runtime_balance_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)
