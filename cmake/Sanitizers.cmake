# Sanitizer builds apply to every target of the tree so that the runtime, the nodes and the
# tests are all instrumented.
# UBSan's vptr check is off: oneTBB's flow graph casts freshly allocated task memory to the task
# type before constructing it (tbb/detail/_flow_graph_impl.h), which the check reports on every
# run, and UBSan cannot suppress it by file. Every other UBSan check is on and fatal.
if(MCPL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
if(MCPL_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# The sanitizer trees compile at -O1 with line tables only (-g1) rather than RelWithDebInfo's
# -O2 -g: a report still names every frame's function, file and line, and a file compiles in
# about half the time (tests/runtime/analysis_test.cpp under ASan: 73.5 s at -O2 -g, 37.0 s at
# -O1 -g1; docs/testing.md).
# The fuzzing tree (scripts/fuzz.sh, clang only): coverage for libFuzzer everywhere, ASan and
# UBSan with it; the fuzz targets add the fuzzer's main (fuzz/CMakeLists.txt).
if(MCPL_FUZZ)
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
if(MCPL_SANITIZE OR MCPL_TSAN OR MCPL_FUZZ)
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
endif()
