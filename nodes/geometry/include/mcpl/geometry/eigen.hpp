#pragma once
// Interop between the geometry kernels and Eigen (CPU code only: the kernels themselves do not
// include Eigen, so the HLS build never sees it). S is float or double (Eigen's scalar).
//   Vec3<S>     <-> Eigen::Matrix<S,3,1>
//   Quat<S>     <-> Eigen::Quaternion<S>      (same Hamilton convention; Eigen stores x,y,z,w)
//   Mat3<S>     <-> Eigen::Matrix<S,3,3>      (ours row-major, Eigen's column-major: by element)
//   Mat4<S>     <-> Eigen::Matrix<S,4,4>
//   DualQuat<S> <-> Eigen::Transform<S,3,Isometry> (Eigen::Isometry3d / 3f)
//   Pose<S>     <-> Eigen::Transform<S,3,Isometry>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/geometry/linalg.hpp"
#include "mcpl/geometry/pose.hpp"
#include "mcpl/geometry/quat.hpp"

namespace mcpl::geometry {

template <class S> Eigen::Matrix<S, 3, 1> to_eigen(const Vec3<S>& v) { return Eigen::Matrix<S, 3, 1>(v.x, v.y, v.z); }
template <class S, int Opt, int R, int C>
Vec3<S> vec3_from_eigen(const Eigen::Matrix<S, 3, 1, Opt, R, C>& v) {
  return {v.x(), v.y(), v.z()};
}

template <class S> Eigen::Quaternion<S> to_eigen(const Quat<S>& q) { return Eigen::Quaternion<S>(q.w, q.x, q.y, q.z); }
template <class S, int Opt> Quat<S> quat_from_eigen(const Eigen::Quaternion<S, Opt>& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

template <class S> Eigen::Matrix<S, 3, 3> to_eigen(const Mat3<S>& m) {
  Eigen::Matrix<S, 3, 3> e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m.m[r][c];
  return e;
}
template <class S, int Opt, int R, int C> Mat3<S> mat3_from_eigen(const Eigen::Matrix<S, 3, 3, Opt, R, C>& e) {
  Mat3<S> m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.m[r][c] = e(r, c);
  return m;
}

template <class S> Eigen::Matrix<S, 4, 4> to_eigen(const Mat4<S>& m) {
  Eigen::Matrix<S, 4, 4> e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = m.m[r][c];
  return e;
}
template <class S, int Opt, int R, int C> Mat4<S> mat4_from_eigen(const Eigen::Matrix<S, 4, 4, Opt, R, C>& e) {
  Mat4<S> m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = e(r, c);
  return m;
}

template <class S> Eigen::Transform<S, 3, Eigen::Isometry> to_isometry(const Pose<S>& a) {
  Eigen::Transform<S, 3, Eigen::Isometry> t = Eigen::Transform<S, 3, Eigen::Isometry>::Identity();
  t.linear() = to_eigen(a.rotation).toRotationMatrix();
  t.translation() = to_eigen(a.translation);
  return t;
}
template <class S> Eigen::Transform<S, 3, Eigen::Isometry> to_isometry(const DualQuat<S>& q) {
  return to_isometry(pose_from_dual_quat(q));
}

// From any Eigen transform whose linear part is a rotation (Isometry, or an Affine/Projective
// holding a rigid motion): the rotation is read from linear(), the translation from
// translation(). q_r.w >= 0.
template <class S, int Mode, int Opt> Pose<S> pose_from_isometry(const Eigen::Transform<S, 3, Mode, Opt>& t) {
  const Eigen::Matrix<S, 3, 3> r = t.linear();
  return {quat_from_matrix(mat3_from_eigen(r)), vec3_from_eigen(Eigen::Matrix<S, 3, 1>(t.translation()))};
}
template <class S, int Mode, int Opt> DualQuat<S> dual_quat_from_isometry(const Eigen::Transform<S, 3, Mode, Opt>& t) {
  return to_dual_quat(pose_from_isometry(t));
}

}  // namespace mcpl::geometry
