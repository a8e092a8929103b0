# Geometry kernels: header-only (templates on the number type), no dependency of their own.
# mcpl/geometry/eigen.hpp, the Eigen interop, needs Eigen3::Eigen, which the target carries so
# that CPU users get it; the kernel headers themselves never include Eigen.
add_library(mcpl_geometry INTERFACE)
add_library(mcpl::geometry ALIAS mcpl_geometry)
target_include_directories(mcpl_geometry INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_geometry INTERFACE mcpl::numeric Eigen3::Eigen)
target_compile_features(mcpl_geometry INTERFACE cxx_std_20)
