#pragma once
// Shared by the geometry tests: reference inputs made with Eigen in double from a seeded
// mcpl::Rng (never with the kernels under test), conversions to the kernels' types in S, and
// tolerances per number type.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <type_traits>

#include "mcpl/geometry.hpp"
#include "mcpl/geometry/eigen.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::geometry::testing {

using Types = ::testing::Types<float, double>;

// How many random cases each property is checked on.
inline constexpr int kCases = 1000;

// Absolute tolerance for unit-sized results (rotations, unit quaternions) and for results of a
// few metres (translations up to about 2 m, points up to about 3 m).
template <class S> constexpr double tol_unit() { return std::is_same_v<S, float> ? 3e-6 : 1e-13; }
template <class S> constexpr double tol_metres() { return std::is_same_v<S, float> ? 2e-5 : 1e-12; }

inline Eigen::Quaterniond eigen_random_quat(Rng& g) {
  Eigen::Quaterniond q(g.normal(), g.normal(), g.normal(), g.normal());
  q.normalize();
  return q;
}
inline Eigen::Vector3d eigen_random_vec(Rng& g, double half_width = 2.0) {
  return {g.uniform(-half_width, half_width), g.uniform(-half_width, half_width), g.uniform(-half_width, half_width)};
}
inline Eigen::Vector3d eigen_random_unit(Rng& g) {
  Eigen::Vector3d v(g.normal(), g.normal(), g.normal());
  return v.normalized();
}
inline Eigen::Isometry3d eigen_random_iso(Rng& g) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = eigen_random_quat(g).toRotationMatrix();
  t.translation() = eigen_random_vec(g);
  return t;
}

// Eigen (double) -> kernel types in S.
template <class S> Vec3<S> to_s(const Eigen::Vector3d& v) { return cast<S>(vec3_from_eigen(v)); }
template <class S> Quat<S> to_s(const Eigen::Quaterniond& q) { return cast<S>(quat_from_eigen(q)); }
template <class S> DualQuat<S> to_s(const Eigen::Isometry3d& t) {
  // Built from the rotation quaternion Eigen computes, not by our quat_from_matrix.
  const Eigen::Quaterniond q(t.linear());
  return from_rotation_translation(to_s<S>(q), to_s<S>(Eigen::Vector3d(t.translation())));
}
// Kernel types in S -> Eigen double.
template <class S> Eigen::Vector3d to_d(const Vec3<S>& v) { return to_eigen(cast<double>(v)); }
template <class S> Eigen::Quaterniond to_d(const Quat<S>& q) { return to_eigen(cast<double>(q)); }
template <class S> Eigen::Isometry3d to_d(const DualQuat<S>& q) { return to_isometry(cast<double>(q)); }

// |a - b| as 4-vectors, the smaller of the two signs (q and -q are one rotation).
inline double quat_gap_up_to_sign(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}
// Largest element difference of two rigid transforms' 3x4 matrices.
inline double iso_gap(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

}  // namespace mcpl::geometry::testing
