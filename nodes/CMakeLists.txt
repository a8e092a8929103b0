# One library per domain folder (geometry/, model/, raster/, ...).
mcpl_add_subdirectories()
