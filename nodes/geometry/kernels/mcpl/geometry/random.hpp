#pragma once
// Random rotations, poses and perturbations as kernels.
//
// The engine is any object with `double uniform()` (uniform in [0, 1)) and `double normal()`
// (standard normal), such as mcpl::Rng (runtime/include/mcpl/runtime/rng.hpp); it is a
// template parameter, so this header does not depend on the runtime. Each function draws a
// fixed number of values in a fixed order (given below), never loops on rejection, so a
// seeded engine gives the same results on every platform and in every schedule.

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/geometry/linalg.hpp"
#include "mcpl/geometry/math.hpp"
#include "mcpl/geometry/pose.hpp"
#include "mcpl/geometry/quat.hpp"

namespace mcpl {
namespace geometry {

// G, the engine, is anything with uniform() (in [0, 1)) and normal() (standard normal), each
// convertible to double: mcpl::Rng on the CPU, the same generator in the HLS build. (A C++14
// kernel cannot say so with a concept; a wrong engine fails to compile at the call.)
// Uniform on SO(3) (Shoemake 1992, "Uniform random rotations"). Draws 3 uniforms u1, u2, u3:
// q = (w, x, y, z) = (sqrt(u1) cos 2 pi u3, sqrt(1-u1) sin 2 pi u2, sqrt(1-u1) cos 2 pi u2,
// sqrt(u1) sin 2 pi u3). Unit norm up to rounding; either sign of w.
template <class S, class G> Quat<S> random_quat(G& g) {
  const S u1 = math::lit<S>(static_cast<double>(g.uniform()));
  const S u2 = math::lit<S>(static_cast<double>(g.uniform()));
  const S u3 = math::lit<S>(static_cast<double>(g.uniform()));
  const S two_pi = math::lit<S>(2.0) * math::pi<S>();
  const S a = math::sqrt(math::one<S>() - u1);
  const S b = math::sqrt(u1);
  const S p = two_pi * u2;
  const S r = two_pi * u3;
  return {b * math::cos(r), a * math::sin(p), a * math::cos(p), b * math::sin(r)};
}

// Uniform on the unit sphere. Draws 2 uniforms: z = 1 - 2 u1, azimuth 2 pi u2.
template <class S, class G> Vec3<S> random_unit_vector(G& g) {
  const S u1 = math::lit<S>(static_cast<double>(g.uniform()));
  const S u2 = math::lit<S>(static_cast<double>(g.uniform()));
  const S one = math::one<S>();
  const S z = one - math::lit<S>(2.0) * u1;
  const S rho = math::sqrt(math::max<S>(one - z * z, math::zero<S>()));
  const S phi = math::lit<S>(2.0) * math::pi<S>() * u2;
  return {rho * math::cos(phi), rho * math::sin(phi), z};
}

// A rotation about a uniformly random axis by an angle ~ N(0, sigma^2) radians.
// Draws 2 uniforms (the axis), then 1 normal (the angle).
template <class S, class G> Quat<S> random_rotation(G& g, S sigma) {
  const Vec3<S> axis = random_unit_vector<S>(g);
  const S angle = sigma * math::lit<S>(static_cast<double>(g.normal()));
  return quat_from_axis_angle(axis, angle);
}

// Uniform in the box [lo, hi] per axis. Draws 3 uniforms (x, y, z).
template <class S, class G> Vec3<S> random_point_in_box(G& g, const Vec3<S>& lo, const Vec3<S>& hi) {
  const S ux = math::lit<S>(static_cast<double>(g.uniform()));
  const S uy = math::lit<S>(static_cast<double>(g.uniform()));
  const S uz = math::lit<S>(static_cast<double>(g.uniform()));
  return {lo.x + ux * (hi.x - lo.x), lo.y + uy * (hi.y - lo.y), lo.z + uz * (hi.z - lo.z)};
}

// A pose with its translation uniform in the box [lo, hi] and its rotation uniform on SO(3).
// Draws 3 uniforms (translation), then 3 uniforms (random_quat).
template <class S, class G> DualQuat<S> random_pose(G& g, const Vec3<S>& lo, const Vec3<S>& hi) {
  const Vec3<S> t = random_point_in_box(g, lo, hi);
  const Quat<S> r = random_quat<S>(g);
  return from_rotation_translation(r, t);
}

// Gaussian noise, S a number type: N(0, sigma^2) per axis. Draws 3 normals (x, y, z).
template <class S, class G> Vec3<S> random_gaussian_vector(G& g, S sigma) {
  const S nx = math::lit<S>(static_cast<double>(g.normal()));
  const S ny = math::lit<S>(static_cast<double>(g.normal()));
  const S nz = math::lit<S>(static_cast<double>(g.normal()));
  return {sigma * nx, sigma * ny, sigma * nz};
}

// The pose moved by noise: its translation plus N(0, sigma_t^2) per axis (outer frame) and its
// rotation turned, about its own origin, by random_rotation(sigma_r): R' = dR R, t' = t + n.
// (The axis being isotropic, turning in the outer or the part frame has the same law.)
// Draws 3 normals (translation), 2 uniforms (axis), 1 normal (angle).
template <class S, class G> DualQuat<S> perturb(const DualQuat<S>& q, G& g, S sigma_t, S sigma_r) {
  const Vec3<S> n = random_gaussian_vector(g, sigma_t);
  const Quat<S> dr = random_rotation(g, sigma_r);
  return from_rotation_translation(dr * q.real, translation(q) + n);
}
template <class S, class G> Pose<S> perturb(const Pose<S>& a, G& g, S sigma_t, S sigma_r) {
  const Vec3<S> n = random_gaussian_vector(g, sigma_t);
  const Quat<S> dr = random_rotation(g, sigma_r);
  return {dr * a.rotation, a.translation + n};
}

}  // namespace geometry
}  // namespace mcpl
