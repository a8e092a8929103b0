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

// What the potential needs of a joint besides its model, worked out once per core call rather
// than per pair: the inverse of the joint's origin, and a revolute joint's limits as the twists
// there and as the sines of their half angles (the comparison that clamps the joint value).
template <class P>
struct JointFrame {
  DualQuat<P> origin_inverse = DualQuat<P>::identity();
  bool has_lower = false, has_upper = false;  // a limit that can clamp (a revolute one within a half turn)
  P lower_sin = geometry::math::zero<P>(), upper_sin = geometry::math::zero<P>();  // sin(limit / 2)
  Quat<P> lower_twist{}, upper_twist{};       // the joint's rotation at each limit
};

template <class P>
JointFrame<P> joint_frame(const JointModel<P>& j) {
  JointFrame<P> f;
  f.origin_inverse = geometry::inverse(j.origin);
  if (j.kind == JointKind::revolute) {
    const P half = geometry::math::lit<P>(0.5), pi = geometry::math::pi<P>();
    // A half angle beyond a quarter turn either way is never passed by the twist's (in [-pi/2, pi/2]).
    f.has_lower = j.lower > -pi;
    f.has_upper = j.upper < pi;
    const P hl = half * j.lower, hu = half * j.upper;
    f.lower_sin = geometry::math::sin<P>(hl);
    f.upper_sin = geometry::math::sin<P>(hu);
    f.lower_twist = Quat<P>{geometry::math::cos<P>(hl), f.lower_sin * j.axis.x, f.lower_sin * j.axis.y, f.lower_sin * j.axis.z};
    f.upper_twist = Quat<P>{geometry::math::cos<P>(hu), f.upper_sin * j.axis.x, f.upper_sin * j.axis.y, f.upper_sin * j.axis.z};
  }
  return f;
}

// psi from m = origin^-1 x_parent^-1 x_child, the child's pose relative to the joint at zero:
// the distance from m to M(q) at the clamped joint value q, which equals the distance from
// x_parent^-1 x_child to origin M(q) (the distance is invariant under a motion applied on the
// left: the translations' difference is rotated, the rotation between them unchanged).
//
// Worked out without the joint value's angle: a revolute joint's twist about its axis is
// (c, s axis) / n with c = m.real.w, s = m.real.vec . axis, n = |(c, s)| (c >= 0: q and -q are one
// rotation); its half angle is below the lower limit's exactly when s < sin(lower / 2) n, the sine
// being increasing on the half angles' [-pi/2, pi/2]; at a limit the twist is the limit's. So one
// square root and two divisions replace the atan2, the sine and cosine, the joint's pose and its
// product with the origin.
template <class Wt, class P>
Wt joint_potential(const JointModel<P>& j, const JointFrame<P>& f, const DualQuat<P>& m, P rotation_weight, Wt beta) {
  const P zero = geometry::math::zero<P>(), two = geometry::math::lit<P>(2.0);
  const Vec3<P> t = geometry::translation(m);
  Vec3<P> t_joint{};      // the translation of M(q)
  Quat<P> r_joint{};      // its rotation (identity unless revolute)
  switch (j.kind) {
    case JointKind::prismatic: {
      P q = geometry::dot(t, j.axis);
      if (q < j.lower) q = j.lower;
      if (q > j.upper) q = j.upper;
      t_joint = j.axis * q;
      break;
    }
    case JointKind::revolute:
    case JointKind::continuous: {
      const Quat<P>& r = m.real;
      P c = r.w, s = r.x * j.axis.x + r.y * j.axis.y + r.z * j.axis.z;
      if (c < zero) {
        c = -c;
        s = -s;
      }
      const P n = geometry::math::sqrt<P>(c * c + s * s);
      const bool turned = geometry::math::tiny<P>() < n;  // else no twist can be read: q = 0
      const bool clamps = j.kind == JointKind::revolute;
      const bool below = clamps && f.has_lower && (turned ? s < f.lower_sin * n : zero < f.lower_sin);
      const bool above = clamps && f.has_upper && (turned ? s > f.upper_sin * n : f.upper_sin < zero);
      if (below) {
        r_joint = f.lower_twist;
      } else if (above) {
        r_joint = f.upper_twist;
      } else if (turned) {
        // Two quotients, each within [-1, 1], rather than 1 / n: in a 16-bit pose format (nothing
        // beyond +-8) 1 / n wraps for n < 1/8, and a wrap near 0 would leave a null twist, whose
        // rotation error reads as 0.
        const P si = s / n;
        r_joint = Quat<P>{c / n, si * j.axis.x, si * j.axis.y, si * j.axis.z};
      }
      // Rotation about the line through axis_point: T(p) R T(-p).
      t_joint = j.axis_point - geometry::rotate(r_joint, j.axis_point);
      break;
    }
    case JointKind::fixed:
      break;
  }
  const Quat<P> e = geometry::conjugate(m.real) * r_joint;
  const P rotation = two * geometry::math::atan2<P>(geometry::norm(e.vec()), geometry::math::abs(e.w));
  const P d = geometry::norm(t - t_joint) + rotation_weight * rotation;
  const Wt arg = -(beta * numeric::convert<Wt>(d));
  return numeric::exp(arg);
}

// psi for one pair of particles. rotation_weight turns radians into metres (the distance is
// translation + weight * rotation); beta is the exponential's rate (1 / metres). The geometry is
// in the pose format P, the exponential in the weight format Wt (mixed precision: a 16-bit pose
// cannot hold beta * d, a weight can). The products are associated as pairwise_core's, so both
// give the same bits.
template <class Wt, class P>
Wt pairwise_potential(const JointModel<P>& j, const DualQuat<P>& x_parent, const DualQuat<P>& x_child, P rotation_weight, Wt beta) {
  const JointFrame<P> f = joint_frame(j);
  const DualQuat<P> m = (f.origin_inverse * geometry::inverse(x_parent)) * x_child;
  return joint_potential<Wt, P>(j, f, m, rotation_weight, beta);
}
// One number type for both.
template <class S>
S pairwise_potential(const JointModel<S>& j, const DualQuat<S>& x_parent, const DualQuat<S>& x_child, S rotation_weight, S beta) {
  return pairwise_potential<S, S>(j, x_parent, x_child, rotation_weight, beta);
}

}  // namespace nbp
}  // namespace mcpl
