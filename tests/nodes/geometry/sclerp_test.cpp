// Screw powers and ScLERP against references built with Eigen alone: the screw of the relative
// motion found from its rotation (AngleAxis) and a linear solve for a point of the axis, the
// special cases against Eigen's slerp and a linear interpolation of the translation.
#include "geometry_test_support.hpp"

namespace mcpl::geometry::testing {
namespace {

// The motion a fraction tau along the screw of `delta` (the shorter way round), by Eigen.
Eigen::Isometry3d eigen_screw_fraction(const Eigen::Isometry3d& delta, double tau) {
  const Eigen::AngleAxisd aa(delta.linear());  // angle in [0, pi]
  const Eigen::Vector3d t = delta.translation();
  if (aa.angle() < 1e-12) return Eigen::Isometry3d(Eigen::Translation3d(tau * t));
  const Eigen::Vector3d l = aa.axis();
  const double d = t.dot(l);
  // The axis point p with p . l = 0: (I - R) p = t - d l, made invertible by adding l l^T.
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity() - delta.linear() + l * l.transpose();
  const Eigen::Vector3d p = a.colPivHouseholderQr().solve(t - d * l);
  return Eigen::Translation3d(p + tau * d * l) * Eigen::AngleAxisd(tau * aa.angle(), l) * Eigen::Translation3d(-p);
}

Eigen::Isometry3d eigen_sclerp(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tau) {
  return a * eigen_screw_fraction(a.inverse() * b, tau);
}

template <class S> class SclerpTest : public ::testing::Test {};
TYPED_TEST_SUITE(SclerpTest, Types);

TYPED_TEST(SclerpTest, PowerScalesTheScrew) {
  using S = TypeParam;
  Rng g(301);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const DualQuat<S> q = to_s<S>(a);
    ASSERT_LT(iso_gap(to_d(power(q, S(0))), Eigen::Isometry3d::Identity()), tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_d(power(q, S(1))), a), 10 * tol_metres<S>()) << "case " << i;
    const DualQuat<S> h = power(q, math::lit<S>(0.5));
    ASSERT_LT(iso_gap(to_d(h * h), a), 10 * tol_metres<S>()) << "case " << i;
    const double tau = g.uniform(-1.0, 2.0);
    ASSERT_LT(iso_gap(to_d(power(q, math::lit<S>(tau))), eigen_screw_fraction(a, tau)), 10 * tol_metres<S>())
        << "case " << i << " tau " << tau;
    // -q is the same motion, so the same power.
    ASSERT_LT(iso_gap(to_d(power(-q, math::lit<S>(tau))), to_d(power(q, math::lit<S>(tau)))), 10 * tol_metres<S>());
  }
}

TYPED_TEST(SclerpTest, EndpointsAreTheInputs) {
  using S = TypeParam;
  Rng g(302);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g), b = eigen_random_iso(g);
    const DualQuat<S> qa = to_s<S>(a), qb = to_s<S>(b);
    ASSERT_LT(iso_gap(to_d(sclerp(qa, qb, S(0))), a), tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_d(sclerp(qa, qb, S(1))), b), 10 * tol_metres<S>()) << "case " << i;
  }
}

TYPED_TEST(SclerpTest, MidpointIsHalfwayAlongTheScrew) {
  using S = TypeParam;
  Rng g(303);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g), b = eigen_random_iso(g);
    const DualQuat<S> qa = to_s<S>(a), qb = to_s<S>(b);
    const DualQuat<S> mid = sclerp(qa, qb, math::lit<S>(0.5));
    ASSERT_LT(iso_gap(to_d(mid), eigen_sclerp(a, b, 0.5)), 10 * tol_metres<S>()) << "case " << i;
    // Halfway: the motion from a to mid, done twice, is the motion from a to b.
    const DualQuat<S> half = inverse(qa) * mid;
    ASSERT_LT(iso_gap(to_d(qa * half * half), b), 10 * tol_metres<S>()) << "case " << i;
    // Any fraction, and at constant angular speed.
    const double tau = g.uniform();
    const DualQuat<S> at = sclerp(qa, qb, math::lit<S>(tau));
    ASSERT_LT(iso_gap(to_d(at), eigen_sclerp(a, b, tau)), 10 * tol_metres<S>()) << "case " << i << " tau " << tau;
    ASSERT_NEAR(math::to_double(pose_error(qa, at).rotation), tau * math::to_double(pose_error(qa, qb).rotation),
                10 * tol_unit<S>());
  }
}

TYPED_TEST(SclerpTest, TheSignOfTheEndpointsDoesNotMatter) {
  using S = TypeParam;
  Rng g(304);
  for (int i = 0; i < kCases; ++i) {
    const DualQuat<S> qa = to_s<S>(eigen_random_iso(g)), qb = to_s<S>(eigen_random_iso(g));
    const S tau = math::lit<S>(g.uniform());
    const Eigen::Isometry3d want = to_d(sclerp(qa, qb, tau));
    ASSERT_LT(iso_gap(to_d(sclerp(qa, -qb, tau)), want), 10 * tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_d(sclerp(-qa, qb, tau)), want), 10 * tol_metres<S>()) << "case " << i;
    // The shorter way round: never more than pi from a, a fraction tau of the way.
    ASSERT_LE(math::to_double(pose_error(qa, sclerp(qa, -qb, tau)).rotation), M_PI * math::to_double(tau) + 1e-4);
  }
}

TYPED_TEST(SclerpTest, PureRotationAboutTheOriginIsSlerp) {
  using S = TypeParam;
  Rng g(305);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond ra = eigen_random_quat(g), rb = eigen_random_quat(g);
    const double tau = g.uniform();
    const DualQuat<S> s = sclerp(from_rotation(to_s<S>(ra)), from_rotation(to_s<S>(rb)), math::lit<S>(tau));
    ASSERT_LT(quat_gap_up_to_sign(to_d(s.real), ra.slerp(tau, rb)), 10 * tol_unit<S>()) << "case " << i;
    ASSERT_LT(to_d(translation(s)).norm(), 10 * tol_metres<S>()) << "case " << i;
  }
}

TYPED_TEST(SclerpTest, RotationAboutAFixedPointKeepsItFixed) {
  using S = TypeParam;
  Rng g(306);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d c = eigen_random_vec(g);
    const Eigen::Quaterniond ra = eigen_random_quat(g), rb = eigen_random_quat(g);
    const Eigen::Isometry3d a = Eigen::Translation3d(c) * ra * Eigen::Translation3d(-c);
    const Eigen::Isometry3d b = Eigen::Translation3d(c) * rb * Eigen::Translation3d(-c);
    const double tau = g.uniform();
    const DualQuat<S> s = sclerp(to_s<S>(a), to_s<S>(b), math::lit<S>(tau));
    ASSERT_LT((to_d(transform(s, to_s<S>(c))) - c).norm(), 10 * tol_metres<S>()) << "case " << i;
    ASSERT_LT(quat_gap_up_to_sign(to_d(s.real), ra.slerp(tau, rb)), 10 * tol_unit<S>()) << "case " << i;
  }
}

TYPED_TEST(SclerpTest, PureTranslationIsLinear) {
  using S = TypeParam;
  Rng g(307);
  for (int i = 0; i < kCases; ++i) {
    // The same rotation at both ends (the identity in a tenth of the cases).
    const Eigen::Quaterniond r = i % 10 == 0 ? Eigen::Quaterniond::Identity() : eigen_random_quat(g);
    const Eigen::Vector3d ta = eigen_random_vec(g), tb = eigen_random_vec(g);
    const double tau = g.uniform(-0.5, 1.5);
    const DualQuat<S> qa = from_rotation_translation(to_s<S>(r), to_s<S>(ta));
    const DualQuat<S> qb = from_rotation_translation(to_s<S>(r), to_s<S>(tb));
    const DualQuat<S> s = sclerp(qa, qb, math::lit<S>(tau));
    ASSERT_LT((to_d(translation(s)) - ((1 - tau) * ta + tau * tb)).norm(), 10 * tol_metres<S>()) << "case " << i;
    ASSERT_LT(quat_gap_up_to_sign(to_d(s.real), r), 10 * tol_unit<S>()) << "case " << i;
  }
}

TYPED_TEST(SclerpTest, SmallAnglesJoinThePureTranslationContinuously) {
  using S = TypeParam;
  Rng g(308);
  const double angles[] = {0.0, 1e-14, 1e-11, 1e-8, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 3e-2};
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const Eigen::Vector3d axis = eigen_random_unit(g);
    const Eigen::Vector3d t = eigen_random_vec(g, 1.0);
    const double tau = g.uniform();
    for (double angle : angles) {
      // b = a moved by a translation t and a rotation of `angle` about a random axis.
      const Eigen::Isometry3d b = a * Eigen::Translation3d(t) * Eigen::AngleAxisd(angle, axis);
      const DualQuat<S> s = sclerp(to_s<S>(a), to_s<S>(b), math::lit<S>(tau));
      const Eigen::Isometry3d got = to_d(s);
      ASSERT_TRUE(got.matrix().allFinite()) << "angle " << angle;
      // Against the straight-line limit: a helix of angle theta leaves the chord by at most
      // about theta |t| / 8.
      const Eigen::Isometry3d line = a * Eigen::Translation3d(tau * t) * Eigen::AngleAxisd(tau * angle, axis);
      ASSERT_LT(iso_gap(got, line), angle * t.norm() + 10 * tol_metres<S>()) << "case " << i << " angle " << angle;
      // And against the exact screw where the reference is well enough conditioned (its axis
      // point is about |t| / angle away, so its own error grows as 1 / angle).
      if (angle >= 1e-4) {
        ASSERT_LT(iso_gap(got, eigen_sclerp(a, b, tau)), 10 * tol_metres<S>() + 1e-14 / angle) << "case " << i << " angle " << angle;
      }
    }
  }
}

}  // namespace
}  // namespace mcpl::geometry::testing
