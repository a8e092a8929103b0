# One GoogleTest executable per folder of the project.
# Test files repeat their helpers' names (load, kPi, EXPECT_HAS, the small processes): each is
# its own translation unit, whatever MCPL_UNITY_BUILD says for the libraries.
set(CMAKE_UNITY_BUILD OFF)
# mcpl_test(name [SERIAL] sources...): SERIAL for tests that measure time and need the cores
# to themselves (ctest then runs them alone).
function(mcpl_test name)
  cmake_parse_arguments(T "SERIAL" "" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  mcpl_warnings(${name})
  # Tests are discovered at build time so ctest lists every case by name.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL ${T_SERIAL})
endfunction()

add_subdirectory(runtime)
foreach(dir nodes data graphs hw apps fuzz)
  if(NOT MCPL_RUNTIME_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
