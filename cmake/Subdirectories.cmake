# Adds every immediate sub-folder of the current source folder that has a CMakeLists.txt, in
# name order: one folder per domain (nodes/), per generator (data/), per test suite.
function(mcpl_add_subdirectories)
  file(GLOB lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
  list(SORT lists)
  foreach(f ${lists})
    get_filename_component(dir ${f} DIRECTORY)
    add_subdirectory(${dir})
  endforeach()
endfunction()
