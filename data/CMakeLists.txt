# Generators of the shipped data (data/objects/, data/scenes/), each in its own folder.
file(GLOB gen_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT gen_lists)
foreach(f ${gen_lists})
  get_filename_component(dir ${f} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
