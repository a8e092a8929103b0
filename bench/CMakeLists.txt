# runtime_bench: a plain harness (no benchmark library) timing the runtime's hand-off cost,
# the overhead of a chain of pass-through stages, and the speedup of a replicated stage.
#   ./bench/runtime_bench            readable table
#   ./bench/runtime_bench --json     one JSON object on stdout
#   ./bench/runtime_bench --quick    small sizes, a few seconds (CI smoke test)
add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE mcpl::runtime nlohmann_json::nlohmann_json)
mcpl_warnings(runtime_bench)
