# The fixed-point types against integer arithmetic and against SystemC's sc_fix (Debian's
# libsystemc-dev), whose quantisation and overflow modes are the ones Vitis implements.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc)
mcpl_test(hw_fixed_tests ap_int_test.cpp ap_fixed_test.cpp ap_fixed_conversion_test.cpp ap_fixed_arith_test.cpp systemc_main.cpp)
target_link_libraries(hw_fixed_tests PRIVATE mcpl::hls PkgConfig::SYSTEMC)
# Its files are each minutes of instantiations: apart, they compile on both cores at once.
set_target_properties(hw_fixed_tests PROPERTIES UNITY_BUILD OFF)
# Debian builds libsystemc as C++17; its headers check that the program says the same.
target_compile_definitions(hw_fixed_tests PRIVATE SC_CPLUSPLUS=201703L)
if(MCPL_SANITIZE OR MCPL_TSAN)
  # Thousands of template instantiations: without debug information and with fewer target
  # formats, the sanitizer tree builds this in a fraction of the time.
  target_compile_definitions(hw_fixed_tests PRIVATE MCPL_HW_FEWER_FORMATS)
  target_compile_options(hw_fixed_tests PRIVATE -g0)
endif()
if(MCPL_SANITIZE)
  # The exhaustive conversions are value types on the stack: UBSan (its bounds check included)
  # is what can find a fault in them, and ASan's instrumentation of their thousands of
  # instantiations took 428 of the file's s to compile (174 s without). The other three files
  # test the same headers under ASan too.
  set_source_files_properties(ap_fixed_conversion_test.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=address)
endif()

# The headers as an HLS tool sees them: C++14, no exceptions, no RTTI.
add_executable(hls_headers_cxx14 cxx14_check.cpp)
set_target_properties(hls_headers_cxx14 PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)
target_compile_options(hls_headers_cxx14 PRIVATE -fno-exceptions -fno-rtti -pedantic)
target_link_libraries(hls_headers_cxx14 PRIVATE mcpl::hls mcpl::numeric)
mcpl_warnings(hls_headers_cxx14)
add_test(NAME HlsHeaders.CompileAsCxx14WithoutExceptions COMMAND hls_headers_cxx14)

# Our hls_stream.h: C simulation and the concurrent simulation with its deadlock check.
mcpl_test(hw_stream_tests hls_stream_test.cpp)
target_link_libraries(hw_stream_tests PRIVATE mcpl::hls_sim)
target_compile_options(hw_stream_tests PRIVATE -Wno-unknown-pragmas)

# Every kernel of nodes/*/kernels/ as an HLS front end sees it (C++14, no exceptions, no RTTI),
# run at static sizes in double, float and fixed point. The header list is read from the folders,
# so a new kernel is checked without being named here.
file(GLOB_RECURSE MCPL_KERNEL_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/nodes/*/kernels/*.hpp)
set(all_kernels "// Written by tests/hw/CMakeLists.txt: every kernel header.\n#pragma once\n")
foreach(h ${MCPL_KERNEL_HEADERS})
  string(APPEND all_kernels "#include \"${h}\"\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/kernel_headers/all_kernels.hpp CONTENT "${all_kernels}")
add_executable(kernels_cxx14 kernels_cxx14.cpp geometry_cxx14.cpp nbp_cxx14.cpp)
set_target_properties(kernels_cxx14 PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)
target_compile_options(kernels_cxx14 PRIVATE -fno-exceptions -fno-rtti -pedantic)
file(GLOB MCPL_KERNEL_DIRS LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/nodes/*/kernels)
target_include_directories(kernels_cxx14 PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/kernel_headers ${MCPL_KERNEL_DIRS}
                           ${PROJECT_SOURCE_DIR}/runtime/include)  # the random engine
target_link_libraries(kernels_cxx14 PRIVATE mcpl::hls mcpl::numeric)
mcpl_warnings(kernels_cxx14)
add_test(NAME HlsKernels.CompileAsCxx14AndComputeInEveryNumberType COMMAND kernels_cxx14)

# mcpl lower and scripts/csim.sh end to end: every design lowered and simulated both ways, bit for
# bit against the CPU run, and the bad inputs. Release tree only: the simulations compile with
# the system compiler whatever the tree's sanitizers.
if(TARGET mcpl AND NOT MCPL_SANITIZE AND NOT MCPL_TSAN)
  add_test(NAME cli_lower_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_lower_test.sh $<TARGET_FILE:mcpl> ${PROJECT_SOURCE_DIR}
                                             ${CMAKE_CURRENT_BINARY_DIR}/cli_lower_out)
  set_tests_properties(cli_lower_end_to_end PROPERTIES TIMEOUT 1200)
  add_test(NAME cli_lower_gaze_end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_lower_gaze_test.sh $<TARGET_FILE:mcpl> ${PROJECT_SOURCE_DIR}
                                                  ${CMAKE_CURRENT_BINARY_DIR}/cli_lower_gaze_out)
  set_tests_properties(cli_lower_gaze_end_to_end PROPERTIES TIMEOUT 900)
endif()

# The canonical form's rules on regions that break them one at a time.
mcpl_test(hw_dataflow_rules_tests dataflow_rules_test.cpp)
target_link_libraries(hw_dataflow_rules_tests PRIVATE mcpl::hw_lower)

# The hardware model: hand-worked cases, the device, and the pose graph's prediction.
mcpl_test(hw_model_tests hardware_model_test.cpp)
target_link_libraries(hw_model_tests PRIVATE mcpl::hw_model mcpl::pose)
target_compile_definitions(hw_model_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mcpl_test(dse_tests dse_test.cpp)
target_link_libraries(dse_tests PRIVATE mcpl::pose mcpl::viz)
target_compile_definitions(dse_tests PRIVATE MCPL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
