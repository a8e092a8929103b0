# mcpl::model — articulated objects: a URDF with its meshes as the Markov random field of the
# pose estimator (one part per mesh-bearing link, one edge per joint chain). See docs/model.md.
add_library(mcpl_model
  src/error.cpp
  src/mesh.cpp
  src/model.cpp
  src/primitives.cpp
  src/resolve.cpp
  src/simplify.cpp
  src/urdf.cpp)
add_library(mcpl::model ALIAS mcpl_model)
target_include_directories(mcpl_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# urdfdom brings tinyxml (its parser's XML library, used here for line numbers and the
# non-finite-number check) and console_bridge (its logger, captured for the error messages).
target_link_libraries(mcpl_model
  PUBLIC Eigen3::Eigen
  PRIVATE mcpl::geometry
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge assimp::assimp
          meshoptimizer::meshoptimizer)
mcpl_warnings(mcpl_model)
