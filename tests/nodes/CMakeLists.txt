# One test executable per node domain folder.
mcpl_add_subdirectories()
