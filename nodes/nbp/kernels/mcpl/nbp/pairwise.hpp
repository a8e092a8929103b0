#pragma once
// The pairwise potential core (the first paper's Section 4.3). With part poses and the joint's
// limits as dual quaternions, psi(X_parent, X_child) is 1 when the child's pose lies inside the
// range the joint allows — between dq_min * X_parent and dq_max * X_parent along the joint's
// motion — and falls exponentially with the distance to that range.
//
// The range is the joint's one-degree-of-freedom motion, rel(q) = origin * M(q), q in
// [lower, upper]; for a screw joint this is exactly the ScLERP path between the two limit poses.
// The kernel projects the observed relative pose on it (the twist angle about the axis for a
// revolute joint, the displacement along it for a prismatic one), clamps the value to the
// limits, and measures the distance (translation + weight * rotation) to the pose there. Off
// the range and off the joint's manifold are both penalised: nothing is exactly 1 that the
// joint cannot reach.
//
// A kernel: C++14, no allocation, bounded loops; the number type S through numeric::traits.

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/geometry/quat.hpp"

namespace mcpl {
namespace nbp {

using geometry::DualQuat;
using geometry::Quat;
using geometry::Vec3;

enum class JointKind { revolute, continuous, prismatic, fixed };

// What the core keeps of an edge: fixed at configuration time.
template <class S>
struct JointModel {
  JointKind kind = JointKind::fixed;
  DualQuat<S> origin = DualQuat<S>::identity();  // child part frame in the parent's at q = 0
  Vec3<S> axis{geometry::math::zero<S>(), geometry::math::zero<S>(), geometry::math::one<S>()};  // unit, child frame
  Vec3<S> axis_point{};  // a point of a revolute axis, child frame
  S lower = geometry::math::zero<S>(), upper = geometry::math::zero<S>();
};

// The joint in another number type (the CPU builds it in double from the URDF).
template <class T, class S>
JointModel<T> cast(const JointModel<S>& j) {
  JointModel<T> o;
  o.kind = j.kind;
  o.origin = geometry::cast<T>(j.origin);
  o.axis = geometry::cast<T>(j.axis);
  o.axis_point = geometry::cast<T>(j.axis_point);
  o.lower = numeric::convert<T>(j.lower);
  o.upper = numeric::convert<T>(j.upper);
  return o;
}

// M(q): the joint's own motion in the child frame.
template <class S>
DualQuat<S> joint_motion(const JointModel<S>& j, S q) {
  switch (j.kind) {
    case JointKind::prismatic:
      return geometry::from_translation(j.axis * q);
    case JointKind::revolute:
    case JointKind::continuous: {
      // Rotation about the line through axis_point: T(p) R T(-p).
      const Quat<S> r = geometry::quat_from_axis_angle(j.axis, q);
      const Vec3<S> t = j.axis_point - geometry::rotate(r, j.axis_point);
      return geometry::from_rotation_translation(r, t);
    }
    case JointKind::fixed:
      break;
  }
  return DualQuat<S>::identity();
}

// The child's pose in the parent's frame at joint value q.
template <class S>
DualQuat<S> joint_pose(const JointModel<S>& j, S q) {
  return j.origin * joint_motion(j, q);
}

// An angle in (-2 pi, 2 pi] (twice an atan2) brought into (-pi, pi]: one turn at most.
template <class S>
S wrap_angle(S a) {
  const S pi = geometry::math::pi<S>();
  const S two_pi = geometry::math::lit<S>(2.0) * pi;
  if (a > pi) a = a - two_pi;
  if (a < -pi) a = a + two_pi;
  return a;
}

// The joint value that best explains `rel` (the child's pose in the parent's frame), unclamped;
// rotations in (-pi, pi] (a revolute range beyond a full turn is not supported).
template <class S>
S joint_value_of(const JointModel<S>& j, const DualQuat<S>& rel) {
  const DualQuat<S> m = geometry::inverse(j.origin) * rel;  // ideally M(q)
  switch (j.kind) {
    case JointKind::prismatic:
      return geometry::dot(geometry::translation(m), j.axis);
    case JointKind::revolute:
    case JointKind::continuous: {
      // Swing-twist: the twist about the axis of the rotation part.
      const Quat<S>& r = m.real;
      const S along = r.x * j.axis.x + r.y * j.axis.y + r.z * j.axis.z;
      // q and -q are one rotation: the angle is brought into (-pi, pi].
      return wrap_angle<S>(geometry::math::lit<S>(2.0) * geometry::math::atan2<S>(along, r.w));
    }
    case JointKind::fixed:
      break;
  }
  return geometry::math::zero<S>();
}

// psi for one pair of particles. rotation_weight turns radians into metres (the distance is
// translation + weight * rotation); beta is the exponential's rate (1 / metres). The geometry is
// in the pose format P, the exponential in the weight format Wt (mixed precision: a 16-bit pose
// cannot hold beta * d, a weight can).
template <class Wt, class P>
Wt pairwise_potential(const JointModel<P>& j, const DualQuat<P>& x_parent, const DualQuat<P>& x_child, P rotation_weight, Wt beta) {
  const DualQuat<P> rel = geometry::inverse(x_parent) * x_child;
  P q = joint_value_of(j, rel);
  if (j.kind != JointKind::continuous) {
    if (q < j.lower) q = j.lower;
    if (q > j.upper) q = j.upper;
  }
  const P d = geometry::distance(rel, joint_pose(j, q), rotation_weight);
  const Wt arg = -(beta * numeric::convert<Wt>(d));
  return numeric::exp(arg);
}
// One number type for both.
template <class S>
S pairwise_potential(const JointModel<S>& j, const DualQuat<S>& x_parent, const DualQuat<S>& x_child, S rotation_weight, S beta) {
  return pairwise_potential<S, S>(j, x_parent, x_child, rotation_weight, beta);
}

}  // namespace nbp
}  // namespace mcpl
