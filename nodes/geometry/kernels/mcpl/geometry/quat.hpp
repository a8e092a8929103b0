#pragma once
// Unit quaternions as kernels: Hamilton convention, stored (w, x, y, z).
//
// Conventions (shared by every header of mcpl/geometry):
//  - Hamilton product: i^2 = j^2 = k^2 = ijk = -1, so ij = k (not the JPL ij = -k).
//  - A unit quaternion q rotates a point p as q p q*; its matrix is the usual right-handed
//    active rotation (what Eigen::Quaternion::toRotationMatrix() gives).
//  - Composition reads right to left, like matrices: (a * b) applies b first, then a.
//    With frames: q_world_part = q_world_parent * q_parent_part.
//  - q and -q are the same rotation. Functions that return an angle return it in [0, pi] and
//    treat q and -q alike; quat_from_matrix returns the representative with w >= 0.
//  - Matrices are plain row-major arrays (Mat3::m[row][col]).
// Kernels: no heap, no exceptions, no loops of variable length, number type S through math::.
#include "mcpl/geometry/linalg.hpp"
#include "mcpl/geometry/math.hpp"

namespace mcpl {
namespace geometry {

template <class S>
struct Quat {
  S w = math::one<S>();
  S x = math::zero<S>();
  S y = math::zero<S>();
  S z = math::zero<S>();

  static constexpr Quat identity() { return {}; }
  static constexpr Quat zero() { return {math::zero<S>(), math::zero<S>(), math::zero<S>(), math::zero<S>()}; }
  constexpr Vec3<S> vec() const { return {x, y, z}; }
  // A pure quaternion (0, v).
  static constexpr Quat pure(const Vec3<S>& v) { return {math::zero<S>(), v.x, v.y, v.z}; }
};

// ---- Arithmetic ------------------------------------------------------------------------------

// Hamilton product.
template <class S> constexpr Quat<S> operator*(const Quat<S>& a, const Quat<S>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
template <class S> constexpr Quat<S> operator+(const Quat<S>& a, const Quat<S>& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class S> constexpr Quat<S> operator-(const Quat<S>& a, const Quat<S>& b) {
  return {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S> constexpr Quat<S> operator-(const Quat<S>& a) { return {-a.w, -a.x, -a.y, -a.z}; }
template <class S> constexpr Quat<S> operator*(typename math::scalar<S>::type s, const Quat<S>& a) { return {s * a.w, s * a.x, s * a.y, s * a.z}; }
template <class S> constexpr Quat<S> operator*(const Quat<S>& a, typename math::scalar<S>::type s) { return s * a; }

template <class S> constexpr Quat<S> conjugate(const Quat<S>& q) { return {q.w, -q.x, -q.y, -q.z}; }
// 4-vector dot product: cos of half the angle between two unit rotations (up to sign).
template <class S> constexpr S dot(const Quat<S>& a, const Quat<S>& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class S> constexpr S squared_norm(const Quat<S>& q) { return dot(q, q); }
template <class S> S norm(const Quat<S>& q) { return math::sqrt(dot(q, q)); }

// q / |q|; a quaternion of norm below tiny<S>() (no rotation can be read from it) gives the
// identity.
template <class S> Quat<S> normalise(const Quat<S>& q) {
  const S n = norm(q);
  if (!(math::tiny<S>() < n)) return Quat<S>::identity();
  return (math::one<S>() / n) * q;
}

// The representative with w >= 0 (the same rotation).
template <class S> constexpr Quat<S> canonical(const Quat<S>& q) { return q.w < math::zero<S>() ? -q : q; }

// Inverse of any non-zero quaternion (the conjugate for a unit one).
template <class S> Quat<S> inverse(const Quat<S>& q) {
  const S n2 = squared_norm(q);
  if (!(math::tiny<S>() < n2)) return Quat<S>::identity();
  return (math::one<S>() / n2) * conjugate(q);
}

// q p q* for a unit q, in 15 multiplications: t = 2 v x p, p' = p + w t + v x t.
template <class S> constexpr Vec3<S> rotate(const Quat<S>& q, const Vec3<S>& p) {
  const Vec3<S> v = q.vec();
  const Vec3<S> t = math::lit<S>(2.0) * cross(v, p);
  return p + q.w * t + cross(v, t);
}

// ---- Axis-angle and rotation vectors ---------------------------------------------------------

template <class S>
struct AxisAngle {
  Vec3<S> axis{math::one<S>(), math::zero<S>(), math::zero<S>()};  // unit
  S angle = math::zero<S>();                                         // radians
};

// Rotation by `angle` radians about `axis` (normalised here; a zero axis gives the identity).
template <class S> Quat<S> quat_from_axis_angle(const Vec3<S>& axis, S angle) {
  const S n = norm(axis);
  if (!(math::tiny<S>() < n)) return Quat<S>::identity();
  const S h = math::lit<S>(0.5) * angle;
  const S k = math::sin(h) / n;
  return {math::cos(h), k * axis.x, k * axis.y, k * axis.z};
}

// Angle in [0, pi] and unit axis; for a rotation below tiny<S>() the axis is x.
template <class S> AxisAngle<S> to_axis_angle(const Quat<S>& q_in) {
  const Quat<S> q = canonical(q_in);
  const Vec3<S> v = q.vec();
  const S s = norm(v);
  AxisAngle<S> aa;
  aa.angle = math::lit<S>(2.0) * math::atan2(s, q.w);
  if (math::tiny<S>() < s) aa.axis = (math::one<S>() / s) * v;
  return aa;
}

// Rotation vector (axis * angle, |w| in radians) to quaternion, and back (|result| <= pi).
template <class S> Quat<S> quat_from_rotation_vector(const Vec3<S>& w) {
  const S angle = norm(w);
  if (!(math::tiny<S>() < angle)) return normalise(Quat<S>{math::one<S>(), math::lit<S>(0.5) * w.x,
                                                           math::lit<S>(0.5) * w.y, math::lit<S>(0.5) * w.z});
  return quat_from_axis_angle(w, angle);
}
template <class S> Vec3<S> to_rotation_vector(const Quat<S>& q) {
  const AxisAngle<S> aa = to_axis_angle(q);
  return aa.angle * aa.axis;
}

// Angle in [0, pi] of the rotation taking a to b (q and -q alike), computed with atan2 so it
// stays accurate for tiny angles (where acos of a dot product loses half the digits).
template <class S> S angular_distance(const Quat<S>& a, const Quat<S>& b) {
  const Quat<S> r = conjugate(a) * b;
  return math::lit<S>(2.0) * math::atan2(norm(r.vec()), math::abs(r.w));
}

// ---- Rotation matrices -----------------------------------------------------------------------

template <class S> constexpr Mat3<S> to_matrix(const Quat<S>& q) {
  const S one = math::one<S>();
  const S two = math::lit<S>(2.0);
  const S xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const S xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const S wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  Mat3<S> r{};
  r.m[0][0] = one - two * (yy + zz);
  r.m[0][1] = two * (xy - wz);
  r.m[0][2] = two * (xz + wy);
  r.m[1][0] = two * (xy + wz);
  r.m[1][1] = one - two * (xx + zz);
  r.m[1][2] = two * (yz - wx);
  r.m[2][0] = two * (xz - wy);
  r.m[2][1] = two * (yz + wx);
  r.m[2][2] = one - two * (xx + yy);
  return r;
}

// A rotation matrix to its unit quaternion (w >= 0), by Shepperd's method: the largest of
// w, x, y, z is taken from the diagonal, so no division by a small number.
template <class S> Quat<S> quat_from_matrix(const Mat3<S>& r) {
  const S one = math::one<S>();
  const S quarter = math::lit<S>(0.25);
  const S two = math::lit<S>(2.0);
  const S m00 = r.m[0][0], m11 = r.m[1][1], m22 = r.m[2][2];
  const S trace = m00 + m11 + m22;
  Quat<S> q;
  if (math::zero<S>() < trace) {
    const S s = two * math::sqrt(trace + one);  // 4w
    const S inv = one / s;
    q = {quarter * s, (r.m[2][1] - r.m[1][2]) * inv, (r.m[0][2] - r.m[2][0]) * inv, (r.m[1][0] - r.m[0][1]) * inv};
  } else if (m11 < m00 && m22 < m00) {
    const S s = two * math::sqrt(math::max<S>(one + m00 - m11 - m22, math::tiny<S>()));  // 4x
    const S inv = one / s;
    q = {(r.m[2][1] - r.m[1][2]) * inv, quarter * s, (r.m[0][1] + r.m[1][0]) * inv, (r.m[0][2] + r.m[2][0]) * inv};
  } else if (m22 < m11) {
    const S s = two * math::sqrt(math::max<S>(one + m11 - m00 - m22, math::tiny<S>()));  // 4y
    const S inv = one / s;
    q = {(r.m[0][2] - r.m[2][0]) * inv, (r.m[0][1] + r.m[1][0]) * inv, quarter * s, (r.m[1][2] + r.m[2][1]) * inv};
  } else {
    const S s = two * math::sqrt(math::max<S>(one + m22 - m00 - m11, math::tiny<S>()));  // 4z
    const S inv = one / s;
    q = {(r.m[1][0] - r.m[0][1]) * inv, (r.m[0][2] + r.m[2][0]) * inv, (r.m[1][2] + r.m[2][1]) * inv, quarter * s};
  }
  return canonical(normalise(q));
}

// ---- Interpolation ---------------------------------------------------------------------------

// Spherical linear interpolation along the shorter arc: t = 0 gives a, t = 1 gives b (or -b,
// the same rotation). Inputs closer than tiny<S>() are interpolated linearly, then normalised.
template <class S> Quat<S> slerp(const Quat<S>& a, const Quat<S>& b_in, S t) {
  const Quat<S> b = dot(a, b_in) < math::zero<S>() ? -b_in : b_in;
  // The angle between the two unit 4-vectors, accurate at both ends of its range.
  const S theta = math::lit<S>(2.0) * math::atan2(norm(b - a), norm(b + a));
  const S s = math::sin(theta);
  if (!(math::tiny<S>() < s)) return normalise((math::one<S>() - t) * a + t * b);
  const S inv = math::one<S>() / s;
  const S ka = math::sin((math::one<S>() - t) * theta) * inv;
  const S kb = math::sin(t * theta) * inv;
  return normalise(ka * a + kb * b);
}

// Number-type conversion (through double).
template <class T, class S> constexpr Quat<T> cast(const Quat<S>& q) {
  return {math::convert<T>(q.w), math::convert<T>(q.x), math::convert<T>(q.y), math::convert<T>(q.z)};
}

}  // namespace geometry
}  // namespace mcpl
