#pragma once
// Unit dual quaternions as kernels: rigid motions of SE(3).
//
// Conventions (in addition to those of quat.hpp):
//  - A dual quaternion is q = q_r + eps q_d with eps^2 = 0; `real` is q_r, `dual` is q_d.
//  - The rigid motion p -> R p + t (rotate first, then translate, t in the outer frame) is the
//    unit dual quaternion with q_r the rotation and q_d = 0.5 * t * q_r (t as the pure
//    quaternion (0, t)); conversely t = 2 q_d q_r*. Unit means |q_r| = 1 and q_r . q_d = 0.
//  - The product is the composition, right to left, as for matrices: (a * b) applies b first,
//    then a, and to_matrix(a * b) = to_matrix(a) * to_matrix(b). With frames:
//    T_world_part = T_world_parent * T_parent_part.
//  - q and -q are the same motion; distances and interpolation treat them alike.
//  - The dataset pose layout is [x, y, z, qw, qx, qy, qz] (translation in metres, then the
//    rotation's unit quaternion, w first).
//  - Screw parameters: a motion is a rotation by `angle` about the line with unit direction
//    `axis` and moment `moment` (= p x axis for any point p on the line) combined with a slide
//    of `displacement` along it (the d of the dual angle theta + eps d; the classical pitch is
//    d / theta). q_r = (cos(theta/2), sin(theta/2) axis),
//    q_d = (-d/2 sin(theta/2), sin(theta/2) moment + d/2 cos(theta/2) axis).
// Kernels: no heap, no exceptions, no loops of variable length, number type S through math::.
#include "mcpl/geometry/linalg.hpp"
#include "mcpl/geometry/math.hpp"
#include "mcpl/geometry/quat.hpp"

namespace mcpl {
namespace geometry {

template <class S>
struct DualQuat {
  Quat<S> real{};                       // rotation q_r (identity by default)
  Quat<S> dual = Quat<S>::zero();       // q_d = 0.5 t q_r

  static constexpr DualQuat identity() { return {}; }
};

// ---- Arithmetic ------------------------------------------------------------------------------

// (a_r + eps a_d)(b_r + eps b_d) = a_r b_r + eps (a_r b_d + a_d b_r): the motion b, then a.
template <class S> constexpr DualQuat<S> operator*(const DualQuat<S>& a, const DualQuat<S>& b) {
  return {a.real * b.real, a.real * b.dual + a.dual * b.real};
}
template <class S> constexpr DualQuat<S> operator+(const DualQuat<S>& a, const DualQuat<S>& b) {
  return {a.real + b.real, a.dual + b.dual};
}
template <class S> constexpr DualQuat<S> operator-(const DualQuat<S>& a) { return {-a.real, -a.dual}; }
template <class S> constexpr DualQuat<S> operator*(typename math::scalar<S>::type s, const DualQuat<S>& a) { return {s * a.real, s * a.dual}; }
template <class S> constexpr DualQuat<S> operator*(const DualQuat<S>& a, typename math::scalar<S>::type s) { return s * a; }

// The three conjugates. conjugate (q_r* + eps q_d*) is the inverse of a unit dual quaternion;
// dual_conjugate (q_r - eps q_d); combined_conjugate (q_r* - eps q_d*), with which a point
// transforms as (1 + eps p) -> q (1 + eps p) combined_conjugate(q).
template <class S> constexpr DualQuat<S> conjugate(const DualQuat<S>& q) { return {conjugate(q.real), conjugate(q.dual)}; }
template <class S> constexpr DualQuat<S> dual_conjugate(const DualQuat<S>& q) { return {q.real, -q.dual}; }
template <class S> constexpr DualQuat<S> combined_conjugate(const DualQuat<S>& q) {
  return {conjugate(q.real), -conjugate(q.dual)};
}

// Inverse of a unit dual quaternion (the motion undone).
template <class S> constexpr DualQuat<S> inverse(const DualQuat<S>& q) { return conjugate(q); }

// The nearest unit dual quaternion: q_r scaled to norm 1, q_d scaled alike and its component
// along q_r removed (q_r . q_d = 0). A real part of norm below tiny<S>() gives the identity.
template <class S> DualQuat<S> normalise(const DualQuat<S>& q) {
  const S n = norm(q.real);
  if (!(math::tiny<S>() < n)) return DualQuat<S>::identity();
  const S inv = math::one<S>() / n;
  const Quat<S> r = inv * q.real;
  const Quat<S> d = inv * q.dual;
  return {r, d - dot(r, d) * r};
}

// The representative with q_r.w >= 0 (the same motion).
template <class S> constexpr DualQuat<S> canonical(const DualQuat<S>& q) {
  return q.real.w < math::zero<S>() ? -q : q;
}

// ---- Rotation and translation ----------------------------------------------------------------

// p -> R(r) p + t. r is taken as given (unit).
template <class S> constexpr DualQuat<S> from_rotation_translation(const Quat<S>& r, const Vec3<S>& t) {
  return {r, math::lit<S>(0.5) * (Quat<S>::pure(t) * r)};
}
template <class S> constexpr DualQuat<S> from_translation(const Vec3<S>& t) {
  return from_rotation_translation(Quat<S>::identity(), t);
}
template <class S> constexpr DualQuat<S> from_rotation(const Quat<S>& r) {
  return {r, Quat<S>::zero()};
}

template <class S> constexpr Quat<S> rotation(const DualQuat<S>& q) { return q.real; }
// t = 2 q_d q_r* (vector part).
template <class S> constexpr Vec3<S> translation(const DualQuat<S>& q) {
  return math::lit<S>(2.0) * (q.dual * conjugate(q.real)).vec();
}

// The point p moved by the motion: R p + t.
template <class S> constexpr Vec3<S> transform(const DualQuat<S>& q, const Vec3<S>& p) {
  return rotate(q.real, p) + translation(q);
}
// A direction (or a vector difference) moved by the motion: R v.
template <class S> constexpr Vec3<S> transform_vector(const DualQuat<S>& q, const Vec3<S>& v) {
  return rotate(q.real, v);
}

// ---- Matrices and the dataset layout ---------------------------------------------------------

// Row-major homogeneous matrix [R t; 0 0 0 1].
template <class S> constexpr Mat4<S> to_matrix(const DualQuat<S>& q) {
  const Mat3<S> r = to_matrix(q.real);
  const Vec3<S> t = translation(q);
  Mat4<S> m = Mat4<S>::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.m[i][j] = r.m[i][j];
  m.m[0][3] = t.x;
  m.m[1][3] = t.y;
  m.m[2][3] = t.z;
  return m;
}

// The rigid transform in the top 3x4 of a row-major homogeneous matrix (the bottom row is not
// read); the rotation block must be a rotation matrix. q_r.w >= 0.
template <class S> Quat<S> rotation_block(const Mat4<S>& m) {
  Mat3<S> r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = m.m[i][j];
  return quat_from_matrix(r);
}
template <class S> DualQuat<S> dual_quat_from_matrix(const Mat4<S>& m) {
  return from_rotation_translation(rotation_block(m), Vec3<S>{m.m[0][3], m.m[1][3], m.m[2][3]});
}

// [x, y, z, qw, qx, qy, qz] (7 values) to a unit dual quaternion; the quaternion is normalised
// (a zero quaternion reads as the identity).
template <class S> DualQuat<S> dual_quat_from_pose7(const S* p) {
  const Quat<S> r = normalise(Quat<S>{p[3], p[4], p[5], p[6]});
  return from_rotation_translation(r, Vec3<S>{p[0], p[1], p[2]});
}
// Writes 7 values [x, y, z, qw, qx, qy, qz] (the quaternion's sign as stored).
template <class S> constexpr void to_pose7(const DualQuat<S>& q, S* out) {
  const Vec3<S> t = translation(q);
  out[0] = t.x;
  out[1] = t.y;
  out[2] = t.z;
  out[3] = q.real.w;
  out[4] = q.real.x;
  out[5] = q.real.y;
  out[6] = q.real.z;
}

// ---- Screw parameters, powers, ScLERP --------------------------------------------------------

template <class S>
struct Screw {
  Vec3<S> axis{math::one<S>(), math::zero<S>(), math::zero<S>()};  // unit direction l
  Vec3<S> moment{};                                                  // m = p x l, p on the axis
  S angle = math::zero<S>();                                         // theta, radians, in [0, pi]
  S displacement = math::zero<S>();                                  // d, metres along the axis
};

// Screw parameters of a unit dual quaternion (q and -q give the same, angle in [0, pi]).
// A rotation below 2 tiny<S>() counts as none: a pure translation has its axis along the
// translation through the origin (moment 0), and the identity the x axis.
template <class S> Screw<S> to_screw(const DualQuat<S>& q_in) {
  const DualQuat<S> q = canonical(q_in);
  const Vec3<S> v = q.real.vec();
  const S s = norm(v);
  const Vec3<S> t = translation(q);
  const S half = math::lit<S>(0.5);
  Screw<S> sc;
  if (math::tiny<S>() < s) {
    const S inv = math::one<S>() / s;
    sc.axis = inv * v;
    sc.angle = math::lit<S>(2.0) * math::atan2(s, q.real.w);
    sc.displacement = dot(t, sc.axis);
    const S cot = q.real.w * inv;  // cot(theta / 2)
    // m = 1/2 (t x l + cot(theta/2) (t - (t . l) l))
    sc.moment = half * (cross(t, sc.axis) + cot * (t - sc.displacement * sc.axis));
  } else {
    const S n = norm(t);
    if (math::tiny<S>() < n) {
      sc.axis = (math::one<S>() / n) * t;
      sc.displacement = n;
    }
  }
  return sc;
}

template <class S> DualQuat<S> from_screw(const Screw<S>& sc) {
  const S half = math::lit<S>(0.5);
  const S h = half * sc.angle;
  const S sh = math::sin(h);
  const S ch = math::cos(h);
  const S hd = half * sc.displacement;
  const Vec3<S> dv = sh * sc.moment + (hd * ch) * sc.axis;
  return {Quat<S>{ch, sh * sc.axis.x, sh * sc.axis.y, sh * sc.axis.z}, Quat<S>{-hd * sh, dv.x, dv.y, dv.z}};
}

// q^tau for a unit q: the same screw with angle and displacement scaled by tau (the shorter
// way round: q and -q give the same result). Computed without the moment's cot(theta/2), so
// it is continuous down to the pure translation: a rotation below tiny<S>() is interpolated
// linearly and its translation scaled by tau.
template <class S> DualQuat<S> power(const DualQuat<S>& q_in, S tau) {
  const DualQuat<S> q = canonical(q_in);
  const Vec3<S> v = q.real.vec();
  const S s = norm(v);
  const Vec3<S> t = translation(q);
  const S half = math::lit<S>(0.5);
  if (!(math::tiny<S>() < s)) {
    const Quat<S> r = normalise(Quat<S>{math::one<S>(), tau * v.x, tau * v.y, tau * v.z});
    return from_rotation_translation(r, tau * t);
  }
  const S inv = math::one<S>() / s;
  const Vec3<S> l = inv * v;
  const S theta = math::lit<S>(2.0) * math::atan2(s, q.real.w);
  const S d = dot(t, l);
  const S h = half * tau * theta;
  const S sh = math::sin(h);
  const S ch = math::cos(h);
  // sin(theta/2) m = q_d.vec - d/2 cos(theta/2) l, so sin(tau theta/2) m = ratio * that.
  const Vec3<S> sm = q.dual.vec() - (half * d * q.real.w) * l;
  const S hd = half * tau * d;
  const Vec3<S> dv = (sh * inv) * sm + (hd * ch) * l;
  return {Quat<S>{ch, sh * l.x, sh * l.y, sh * l.z}, Quat<S>{-hd * sh, dv.x, dv.y, dv.z}};
}

// Screw linear interpolation a (a^-1 b)^tau: tau = 0 gives a, tau = 1 gives b (up to sign),
// and in between the motion moves at constant speed along the screw from a to b, the shorter
// way round (power() takes the representative of a^-1 b with w >= 0, so the signs of a and b
// do not matter). A pure rotation about a fixed point interpolates the rotation by slerp and
// keeps that point fixed; a pure translation interpolates the translation linearly.
template <class S> DualQuat<S> sclerp(const DualQuat<S>& a, const DualQuat<S>& b, S tau) {
  return normalise(a * power(conjugate(a) * b, tau));
}

// ---- Distance --------------------------------------------------------------------------------

template <class S>
struct PoseError {
  S translation = math::zero<S>();  // |t_a - t_b|, metres
  S rotation = math::zero<S>();     // angle of the rotation from a to b, radians in [0, pi]
};

template <class S> PoseError<S> pose_error(const DualQuat<S>& a, const DualQuat<S>& b) {
  return {norm(translation(a) - translation(b)), angular_distance(a.real, b.real)};
}

// translation + weight * rotation (metres + weight [m/rad] * radians). Zero for the same
// motion, symmetric, the same for q and -q, and a metric for weight >= 0.
template <class S> S distance(const DualQuat<S>& a, const DualQuat<S>& b, S weight) {
  const PoseError<S> e = pose_error(a, b);
  return e.translation + weight * e.rotation;
}

// Number-type conversion (through double).
template <class T, class S> constexpr DualQuat<T> cast(const DualQuat<S>& q) {
  return {cast<T>(q.real), cast<T>(q.dual)};
}

}  // namespace geometry
}  // namespace mcpl
