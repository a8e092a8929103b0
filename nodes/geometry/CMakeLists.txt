# Geometry: header-only templates on the number type.
#   kernels/  the kernels (C++14, HLS-valid: linalg, quaternions, dual quaternions, poses,
#             random draws), lowered by `mcpl lower` with the kernels that use them;
#   include/  the CPU side: mcpl/geometry/eigen.hpp, the Eigen interop, which is why the target
#             carries Eigen3::Eigen (the kernel headers never include Eigen).
add_library(mcpl_geometry INTERFACE)
add_library(mcpl::geometry ALIAS mcpl_geometry)
target_include_directories(mcpl_geometry INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mcpl_geometry INTERFACE mcpl::numeric Eigen3::Eigen)
target_compile_features(mcpl_geometry INTERFACE cxx_std_20)
