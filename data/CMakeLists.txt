# Generators of the shipped data (data/objects/, data/scenes/), one folder each.
mcpl_add_subdirectories()
