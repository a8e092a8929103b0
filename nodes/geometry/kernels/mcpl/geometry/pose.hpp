#pragma once
// SE(3) poses as a unit quaternion and a translation: p -> R p + t, the same motion as the
// dual quaternion (q_r, 0.5 t q_r), with the same conventions (quat.hpp, dual_quat.hpp):
// (a * b) applies b first, T_world_part = T_world_parent * T_parent_part.
// Use Pose where the translation is read often (rendering, kinematics), DualQuat where motions
// are blended, interpolated along screws or compared.
#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/geometry/linalg.hpp"
#include "mcpl/geometry/quat.hpp"

namespace mcpl {
namespace geometry {

template <class S>
struct Pose {
  Quat<S> rotation{};      // unit
  Vec3<S> translation{};   // metres

  static constexpr Pose identity() { return {}; }
};

template <class S> constexpr Pose<S> operator*(const Pose<S>& a, const Pose<S>& b) {
  return {a.rotation * b.rotation, rotate(a.rotation, b.translation) + a.translation};
}
template <class S> constexpr Pose<S> inverse(const Pose<S>& a) {
  const Quat<S> ri = conjugate(a.rotation);
  return {ri, -rotate(ri, a.translation)};
}
template <class S> constexpr Vec3<S> transform(const Pose<S>& a, const Vec3<S>& p) {
  return rotate(a.rotation, p) + a.translation;
}
// The rotation renormalised (a pose accumulated from many products drifts).
template <class S> Pose<S> normalise(const Pose<S>& a) { return {normalise(a.rotation), a.translation}; }

template <class S> constexpr DualQuat<S> to_dual_quat(const Pose<S>& a) {
  return from_rotation_translation(a.rotation, a.translation);
}
template <class S> constexpr Pose<S> pose_from_dual_quat(const DualQuat<S>& q) { return {q.real, translation(q)}; }

template <class S> constexpr Mat4<S> to_matrix(const Pose<S>& a) {
  const Mat3<S> r = to_matrix(a.rotation);
  Mat4<S> m = Mat4<S>::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.m[i][j] = r.m[i][j];
  m.m[0][3] = a.translation.x;
  m.m[1][3] = a.translation.y;
  m.m[2][3] = a.translation.z;
  return m;
}
template <class S> Pose<S> pose_from_matrix(const Mat4<S>& m) {
  return {rotation_block(m), Vec3<S>{m.m[0][3], m.m[1][3], m.m[2][3]}};
}

// [x, y, z, qw, qx, qy, qz]: 7 values.
template <class S> Pose<S> pose_from_pose7(const S* p) {
  return {normalise(Quat<S>{p[3], p[4], p[5], p[6]}), Vec3<S>{p[0], p[1], p[2]}};
}
template <class S> constexpr void to_pose7(const Pose<S>& a, S* out) {
  out[0] = a.translation.x;
  out[1] = a.translation.y;
  out[2] = a.translation.z;
  out[3] = a.rotation.w;
  out[4] = a.rotation.x;
  out[5] = a.rotation.y;
  out[6] = a.rotation.z;
}

template <class S> PoseError<S> pose_error(const Pose<S>& a, const Pose<S>& b) {
  return {norm(a.translation - b.translation), angular_distance(a.rotation, b.rotation)};
}
template <class S> S distance(const Pose<S>& a, const Pose<S>& b, S weight) {
  const PoseError<S> e = pose_error(a, b);
  return e.translation + weight * e.rotation;
}

template <class T, class S> constexpr Pose<T> cast(const Pose<S>& a) {
  return {cast<T>(a.rotation), cast<T>(a.translation)};
}

}  // namespace geometry
}  // namespace mcpl
