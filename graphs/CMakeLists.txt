add_subdirectory(example)
add_subdirectory(pose)
