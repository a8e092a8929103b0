# One GoogleTest executable per folder of the project.
function(mcpl_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  mcpl_warnings(${name})
  # Tests are discovered at build time so ctest lists every case by name.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(runtime)
foreach(dir nodes graphs hw apps)
  if(NOT MCPL_RUNTIME_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
