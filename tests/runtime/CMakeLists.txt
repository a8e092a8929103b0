mcpl_test(runtime_tests
  channel_test.cpp
  builder_test.cpp
  determinism_test.cpp
  deadlock_test.cpp
  failure_test.cpp
  virtual_time_test.cpp
  record_replicas_test.cpp
  adapters_test.cpp
  burst_priority_test.cpp
  concurrent_graphs_test.cpp
  interrupt_test.cpp
  fault_injection_test.cpp)
target_link_libraries(runtime_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)

# The profile tests: stall shares on known rate mismatches, in virtual time (exact), and one
# wall-clock run each that checks only what load cannot change: they need no cores of their own.
mcpl_test(runtime_profile_tests profile_test.cpp)
target_link_libraries(runtime_profile_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)

# The bottleneck analysis on known rate mismatches, in virtual time on two virtual cores.
mcpl_test(runtime_analysis_tests analysis_test.cpp)
target_link_libraries(runtime_analysis_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)

# FIFO sizing: the replay and the sizing on hand-made records, recording real runs.
mcpl_test(runtime_fifo_sizing_tests fifo_sizing_test.cpp)
target_link_libraries(runtime_fifo_sizing_tests PRIVATE mcpl::runtime)

# Stream balancing: pipelines in virtual time (exact), one on the wall clock, the search rules
# on a model.
mcpl_test(runtime_balance_tests balance_test.cpp)
target_link_libraries(runtime_balance_tests PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)
