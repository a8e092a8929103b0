# The generator of data/objects/: the six ToolParts tools as URDF + binary STL (`mcpl objects`).
add_library(mcpl_datagen_tools
  src/mesh.cpp
  src/stl.cpp
  src/urdf.cpp
  src/tools.cpp
  src/clamp.cpp
  src/pliers.cpp
  src/screwdriver.cpp
  src/flashlight.cpp)
add_library(mcpl::datagen_tools ALIAS mcpl_datagen_tools)
target_include_directories(mcpl_datagen_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_datagen_tools PUBLIC Eigen3::Eigen)
mcpl_warnings(mcpl_datagen_tools)
# One file per tool, each with its own handle(), kPi...: kept as separate translation units.
set_target_properties(mcpl_datagen_tools PROPERTIES UNITY_BUILD OFF)
