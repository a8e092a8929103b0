// Quaternion kernels against Eigen (double) on random inputs, for float and double.
#include "geometry_test_support.hpp"

namespace mcpl::geometry::testing {
namespace {

template <class S> class QuatTest : public ::testing::Test {};
TYPED_TEST_SUITE(QuatTest, Types);

TYPED_TEST(QuatTest, HamiltonProductMatchesEigen) {
  using S = TypeParam;
  Rng g(101);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond a = eigen_random_quat(g), b = eigen_random_quat(g);
    const Eigen::Quaterniond want = a * b;
    const Eigen::Quaterniond got = to_d(to_s<S>(a) * to_s<S>(b));
    ASSERT_LT((got.coeffs() - want.coeffs()).norm(), tol_unit<S>()) << "case " << i;
  }
  // The Hamilton rule itself: i j = k (JPL would give -k).
  const Quat<S> i{math::zero<S>(), math::one<S>(), math::zero<S>(), math::zero<S>()};
  const Quat<S> j{math::zero<S>(), math::zero<S>(), math::one<S>(), math::zero<S>()};
  const Quat<S> k = i * j;
  EXPECT_EQ(k.w, S(0));
  EXPECT_EQ(k.x, S(0));
  EXPECT_EQ(k.y, S(0));
  EXPECT_EQ(k.z, S(1));
}

TYPED_TEST(QuatTest, RotatePointMatchesEigen) {
  using S = TypeParam;
  Rng g(102);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond q = eigen_random_quat(g);
    const Eigen::Vector3d p = eigen_random_vec(g);
    const Eigen::Vector3d want = q * p;
    const Eigen::Vector3d got = to_d(rotate(to_s<S>(q), to_s<S>(p)));
    ASSERT_LT((got - want).norm(), tol_metres<S>()) << "case " << i;
  }
}

TYPED_TEST(QuatTest, ConjugateUndoesTheRotationAndNormaliseGivesUnitNorm) {
  using S = TypeParam;
  Rng g(103);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond qd = eigen_random_quat(g);
    const Quat<S> q = to_s<S>(qd);
    EXPECT_LT(quat_gap_up_to_sign(to_d(q * conjugate(q)), Eigen::Quaterniond::Identity()), tol_unit<S>());
    EXPECT_LT((to_d(conjugate(q)).coeffs() - qd.conjugate().coeffs()).norm(), tol_unit<S>());
    // A scaled quaternion normalises back to the unit one, and inverse() inverts it.
    const S scale = math::lit<S>(0.1 + 5.0 * g.uniform());
    const Quat<S> big = scale * q;
    EXPECT_NEAR(math::to_double(norm(normalise(big))), 1.0, tol_unit<S>());
    EXPECT_LT((to_d(normalise(big)).coeffs() - qd.coeffs()).norm(), tol_unit<S>());
    EXPECT_LT(quat_gap_up_to_sign(to_d(big * inverse(big)), Eigen::Quaterniond::Identity()), tol_unit<S>());
  }
  // No rotation can be read from a zero quaternion: the identity, not a NaN.
  const Quat<S> n = normalise(Quat<S>::zero());
  EXPECT_EQ(n.w, S(1));
  EXPECT_EQ(n.x, S(0));
}

TYPED_TEST(QuatTest, AxisAngleMatchesEigenAngleAxis) {
  using S = TypeParam;
  Rng g(104);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d axis = eigen_random_unit(g);
    const double angle = g.uniform(-6.0, 6.0);
    const Eigen::Quaterniond want(Eigen::AngleAxisd(angle, axis));
    // The axis is normalised by the kernel: pass it scaled.
    const Quat<S> q = quat_from_axis_angle(to_s<S>(Eigen::Vector3d(2.5 * axis)), math::lit<S>(angle));
    ASSERT_LT((to_d(q).coeffs() - want.coeffs()).norm(), tol_unit<S>()) << "case " << i;
    // And back: angle in [0, pi], axis and angle those of Eigen's AngleAxis of the same rotation.
    const Eigen::AngleAxisd back(want);
    const AxisAngle<S> aa = to_axis_angle(q);
    ASSERT_NEAR(math::to_double(aa.angle), back.angle(), 10 * tol_unit<S>()) << "case " << i;
    ASSERT_LT((to_d(aa.axis) - back.axis()).norm(), 1e3 * tol_unit<S>()) << "case " << i;
    // Rotation vectors round trip (up to the sign of q).
    const Quat<S> rv = quat_from_rotation_vector(to_rotation_vector(q));
    ASSERT_LT(quat_gap_up_to_sign(to_d(rv), want), 10 * tol_unit<S>()) << "case " << i;
  }
  // A zero axis is the identity whatever the angle.
  const Quat<S> z = quat_from_axis_angle(Vec3<S>{}, math::lit<S>(1.0));
  EXPECT_EQ(z.w, S(1));
}

TYPED_TEST(QuatTest, RotationMatrixMatchesEigenAndRoundTrips) {
  using S = TypeParam;
  Rng g(105);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond qd = eigen_random_quat(g);
    const Eigen::Matrix3d want = qd.toRotationMatrix();
    const Mat3<S> m = to_matrix(to_s<S>(qd));
    const Eigen::Matrix3d got = to_eigen(cast<double>(m));
    ASSERT_LT((got - want).cwiseAbs().maxCoeff(), tol_unit<S>()) << "case " << i;
    // Matrix -> quaternion (our Shepperd) against Eigen's, and w >= 0.
    const Quat<S> back = quat_from_matrix(cast<S>(mat3_from_eigen(want)));
    ASSERT_LT(quat_gap_up_to_sign(to_d(back), qd), 10 * tol_unit<S>()) << "case " << i;
    ASSERT_GE(back.w, S(0));
  }
}

TYPED_TEST(QuatTest, MatrixToQuaternionCoversEveryBranchNearHalfTurns) {
  using S = TypeParam;
  // Rotations near pi make the trace about -1: each of the x, y, z branches of Shepperd's method
  // is taken, and the half turns exactly about x, y, z hit the zero-w case.
  Rng g(106);
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                  Eigen::Vector3d(1, 1, 0).normalized(), Eigen::Vector3d(0, -1, 1).normalized()};
  for (const Eigen::Vector3d& base : axes) {
    for (double angle : {M_PI, M_PI - 1e-3, M_PI - 0.3, 2.5, 0.0, 1e-4}) {
      const Eigen::Quaterniond qd(Eigen::AngleAxisd(angle, base));
      const Quat<S> q = quat_from_matrix(cast<S>(mat3_from_eigen(qd.toRotationMatrix())));
      EXPECT_LT(quat_gap_up_to_sign(to_d(q), qd), 10 * tol_unit<S>()) << "angle " << angle << " axis " << base.transpose();
    }
  }
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d axis = eigen_random_unit(g);
    const Eigen::Quaterniond qd(Eigen::AngleAxisd(M_PI - 1e-2 * g.uniform(), axis));
    const Quat<S> q = quat_from_matrix(cast<S>(mat3_from_eigen(qd.toRotationMatrix())));
    ASSERT_LT(quat_gap_up_to_sign(to_d(q), qd), 10 * tol_unit<S>()) << "case " << i;
  }
}

TYPED_TEST(QuatTest, SlerpMatchesEigenSlerp) {
  using S = TypeParam;
  Rng g(107);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond a = eigen_random_quat(g), b = eigen_random_quat(g);
    const double t = g.uniform();
    const Eigen::Quaterniond want = a.slerp(t, b);  // Eigen takes the shorter arc too
    const Quat<S> got = slerp(to_s<S>(a), to_s<S>(b), math::lit<S>(t));
    ASSERT_LT(quat_gap_up_to_sign(to_d(got), want), 10 * tol_unit<S>()) << "case " << i << " t " << t;
  }
  // Endpoints, and two inputs that are the same rotation (the small-angle branch).
  const Quat<S> a = to_s<S>(eigen_random_quat(g)), b = to_s<S>(eigen_random_quat(g));
  EXPECT_LT(quat_gap_up_to_sign(to_d(slerp(a, b, S(0))), to_d(a)), tol_unit<S>());
  EXPECT_LT(quat_gap_up_to_sign(to_d(slerp(a, b, S(1))), to_d(b)), 10 * tol_unit<S>());
  EXPECT_LT(quat_gap_up_to_sign(to_d(slerp(a, -a, math::lit<S>(0.3))), to_d(a)), tol_unit<S>());
}

TYPED_TEST(QuatTest, AngularDistanceMatchesEigenAndIgnoresTheSign) {
  using S = TypeParam;
  Rng g(108);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond a = eigen_random_quat(g), b = eigen_random_quat(g);
    const double want = a.angularDistance(b);
    ASSERT_NEAR(math::to_double(angular_distance(to_s<S>(a), to_s<S>(b))), want, 10 * tol_unit<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(angular_distance(to_s<S>(a), -to_s<S>(b))), want, 10 * tol_unit<S>()) << "case " << i;
  }
}

}  // namespace
}  // namespace mcpl::geometry::testing
