# mcpl::metrics — the pose errors the estimators report per part: symmetry axes of part meshes,
# translation and rotation errors, ADD and ADD-S. See docs/metrics.md.
add_library(mcpl_metrics
  src/surface.cpp
  src/symmetry.cpp
  src/errors.cpp)
add_library(mcpl::metrics ALIAS mcpl_metrics)
target_include_directories(mcpl_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_metrics PUBLIC mcpl::model Eigen3::Eigen)
mcpl_warnings(mcpl_metrics)
