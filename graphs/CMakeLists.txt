add_subdirectory(example)
add_subdirectory(pose)
add_subdirectory(gaze)
add_subdirectory(hpe)
