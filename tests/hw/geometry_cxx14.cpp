// The geometry kernels in fixed point (C++14, as the HLS front end compiles them): every
// operation the NBP kernels build on, in ap_fixed<32, 8>, against the same kernels in double.
// Part of kernels_cxx14; returns the number of wrong results.
#include <stdio.h>

#include "cxx14_checks.hpp"

#include "ap_fixed.h"
#include "mcpl/geometry.hpp"

namespace {

typedef ap_fixed<32, 8, AP_RND, AP_SAT> Fx;
using namespace mcpl::geometry;

int wrong = 0;
void near(double a, double b, double tol, const char* what) {
  const double d = a - b;
  if (!((d < 0 ? -d : d) <= tol)) {
    printf("wrong: %s: fixed %.9f, double %.9f\n", what, a, b);
    ++wrong;
  }
}
void near(const Vec3<Fx>& a, const Vec3<double>& b, double tol, const char* what) {
  near(a.x.to_double(), b.x, tol, what);
  near(a.y.to_double(), b.y, tol, what);
  near(a.z.to_double(), b.z, tol, what);
}
void near(const Quat<Fx>& a, const Quat<double>& b, double tol, const char* what) {
  // q and -q are one rotation
  const double s = (a.w.to_double() * b.w + a.x.to_double() * b.x + a.y.to_double() * b.y + a.z.to_double() * b.z) < 0 ? -1.0 : 1.0;
  near(a.w.to_double(), s * b.w, tol, what);
  near(a.x.to_double(), s * b.x, tol, what);
  near(a.y.to_double(), s * b.y, tol, what);
  near(a.z.to_double(), s * b.z, tol, what);
}
void near(const DualQuat<Fx>& a, const DualQuat<double>& b, double tol, const char* what) {
  near(translation(a), translation(b), tol, what);
  near(a.real, b.real, tol, what);
}

using mcpl_cxx14::Script;

}  // namespace

int check_geometry() {
  const double tol = 2e-4;  // 24 fraction bits, a few dozen operations deep
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Script gd = {seed}, gf = {seed};
    const Vec3<double> lo = {-0.5, -0.5, 0.2}, hi = {0.5, 0.5, 1.5};
    const Vec3<Fx> lof = cast<Fx>(lo), hif = cast<Fx>(hi);
    const DualQuat<double> a = random_pose(gd, lo, hi), b = random_pose(gd, lo, hi);
    const DualQuat<Fx> af = random_pose(gf, lof, hif), bf = random_pose(gf, lof, hif);
    near(af, a, tol, "random_pose");
    near(af * bf, a * b, tol, "product");
    near(inverse(af) * bf, inverse(a) * b, tol, "inverse");
    const Vec3<double> p = {0.1, -0.2, 0.3};
    near(transform(af, cast<Fx>(p)), transform(a, p), tol, "transform");
    near(dual_quat_from_matrix(to_matrix(af)), dual_quat_from_matrix(to_matrix(a)), tol, "matrix round trip");
    near(sclerp(af, bf, Fx(0.3)), sclerp(a, b, 0.3), 4 * tol, "sclerp");
    near(from_screw(to_screw(af)), from_screw(to_screw(a)), 4 * tol, "screw round trip");
    near(normalise(af), normalise(a), tol, "normalise");
    near(distance(af, bf, Fx(0.1)).to_double(), distance(a, b, 0.1), 4 * tol, "distance");
    near(perturb(af, gf, Fx(0.01), Fx(0.1)), perturb(a, gd, 0.01, 0.1), 4 * tol, "perturb");
    const Vec3<double> w = {0.3, -0.1, 0.2};
    near(to_rotation_vector(quat_from_rotation_vector(cast<Fx>(w))), to_rotation_vector(quat_from_rotation_vector(w)), tol, "rotation vector");
    near(slerp(af.real, bf.real, Fx(0.7)), slerp(a.real, b.real, 0.7), 4 * tol, "slerp");
    near(angular_distance(af.real, bf.real).to_double(), angular_distance(a.real, b.real), 4 * tol, "angular_distance");
    const Pose<double> pa = pose_from_dual_quat(a), pb = pose_from_dual_quat(b);
    const Pose<Fx> paf = pose_from_dual_quat(af), pbf = pose_from_dual_quat(bf);
    near(to_dual_quat(paf * inverse(pbf)), to_dual_quat(pa * inverse(pb)), tol, "pose product");
  }
  return wrong;
}
