// Random rotations, poses and perturbations: unit norm, the moments and the angle law of the
// uniform distribution on SO(3), the box, the noise's spread, reproducibility from the seed.
#include <algorithm>
#include <vector>

#include "geometry_test_support.hpp"

namespace mcpl::geometry::testing {
namespace {

// An engine that is not mcpl::Rng: anything with uniform() and normal() will do.
struct CountingEngine {
  Rng inner{7};
  int uniforms = 0, normals = 0;
  double uniform() { ++uniforms; return inner.uniform(); }
  double normal() { ++normals; return inner.normal(); }
};
// An engine that replays fixed values, to check what is drawn in which order.
struct ScriptedEngine {
  double uniforms[8] = {0.1, 0.5, 0.9, 0.25, 0.75, 0.0, 0.3, 0.6};
  double normals[4] = {1.0, -2.0, 0.5, 1.5};
  int next_uniform = 0, next_normal = 0;
  double uniform() { return uniforms[next_uniform++ % 8]; }
  double normal() { return normals[next_normal++ % 4]; }
};

template <class S> class RandomTest : public ::testing::Test {};
TYPED_TEST_SUITE(RandomTest, Types);

constexpr int kSamples = 20000;

TYPED_TEST(RandomTest, RandomQuaternionsHaveUnitNorm) {
  using S = TypeParam;
  Rng g(401);
  for (int i = 0; i < kSamples; ++i) {
    const Quat<S> q = random_quat<S>(g);
    ASSERT_NEAR(math::to_double(norm(q)), 1.0, 10 * tol_unit<S>()) << "sample " << i;
  }
}

TYPED_TEST(RandomTest, RandomRotationsHaveTheMomentsOfTheUniformLaw) {
  using S = TypeParam;
  Rng g(402);
  // Uniform on SO(3): E[R] = 0 and E[R_ij^2] = 1/3; on S^3: E[q_k^2] = 1/4, E[q_k] = 0.
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero(), mean_sq = Eigen::Matrix3d::Zero();
  Eigen::Vector4d q_sq = Eigen::Vector4d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const Quat<S> q = random_quat<S>(g);
    const Eigen::Matrix3d r = to_eigen(cast<double>(to_matrix(q)));
    mean += r;
    mean_sq += r.cwiseProduct(r);
    const Eigen::Vector4d c = to_d(q).coeffs();
    q_sq += c.cwiseProduct(c);
  }
  mean /= kSamples;
  mean_sq /= kSamples;
  q_sq /= kSamples;
  // Standard error of a mean entry: sqrt(1/3 / N) = 0.004; allow 5 of them.
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.02) << mean;
  EXPECT_LT((mean_sq.array() - 1.0 / 3.0).abs().maxCoeff(), 0.02) << mean_sq;
  EXPECT_LT((q_sq.array() - 0.25).abs().maxCoeff(), 0.01) << q_sq.transpose();
}

TYPED_TEST(RandomTest, RandomRotationAnglesFollowTheHaarLaw) {
  using S = TypeParam;
  Rng g(403);
  // Under the uniform law the rotation angle has CDF (theta - sin theta) / pi on [0, pi].
  std::vector<double> angles(kSamples);
  for (double& a : angles) a = math::to_double(to_axis_angle(random_quat<S>(g)).angle);
  std::sort(angles.begin(), angles.end());
  double ks = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double f = (angles[i] - std::sin(angles[i])) / M_PI;
    ks = std::max({ks, std::abs(f - double(i) / kSamples), std::abs(f - double(i + 1) / kSamples)});
  }
  // Kolmogorov-Smirnov at the 0.1% level: 1.95 / sqrt(N).
  EXPECT_LT(ks, 1.95 / std::sqrt(double(kSamples)));
}

TYPED_TEST(RandomTest, RandomUnitVectorsCoverTheSphereEvenly) {
  using S = TypeParam;
  Rng g(404);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d v = to_d(random_unit_vector<S>(g));
    ASSERT_NEAR(v.norm(), 1.0, 10 * tol_unit<S>());
    mean += v;
    sq += v.cwiseProduct(v);
  }
  mean /= kSamples;
  sq /= kSamples;
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.02) << mean.transpose();
  EXPECT_LT((sq.array() - 1.0 / 3.0).abs().maxCoeff(), 0.02) << sq.transpose();
}

TYPED_TEST(RandomTest, RandomPosesLieInTheBox) {
  using S = TypeParam;
  Rng g(405);
  const Vec3<S> lo{math::lit<S>(-0.5), math::lit<S>(0.1), math::lit<S>(0.6)};
  const Vec3<S> hi{math::lit<S>(0.5), math::lit<S>(0.3), math::lit<S>(1.2)};
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), mn = Eigen::Vector3d::Constant(1e9), mx = -mn;
  for (int i = 0; i < kSamples; ++i) {
    const DualQuat<S> q = random_pose(g, lo, hi);
    ASSERT_NEAR(math::to_double(norm(q.real)), 1.0, 10 * tol_unit<S>());
    ASSERT_NEAR(math::to_double(dot(q.real, q.dual)), 0.0, 10 * tol_unit<S>());
    const Eigen::Vector3d t = to_d(translation(q));
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], to_d(lo)[k] - tol_metres<S>());
      ASSERT_LE(t[k], to_d(hi)[k] + tol_metres<S>());
    }
    mean += t;
    mn = mn.cwiseMin(t);
    mx = mx.cwiseMax(t);
  }
  mean /= kSamples;
  EXPECT_LT((mean - Eigen::Vector3d(0.0, 0.2, 0.9)).cwiseAbs().maxCoeff(), 0.01) << mean.transpose();
  // The three coordinates are independent draws: the correlations are near zero.
  {
    Rng h(415);
    Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
    Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
    for (int i = 0; i < kSamples; ++i) {
      const Eigen::Vector3d t = to_d(random_point_in_box(h, lo, hi));
      m1 += t;
      m2 += t * t.transpose();
    }
    m1 /= kSamples;
    const Eigen::Matrix3d cov = m2 / kSamples - m1 * m1.transpose();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < r; ++c)
        EXPECT_LT(std::abs(cov(r, c) / std::sqrt(cov(r, r) * cov(c, c))), 0.03) << r << "," << c;
  }
  // x, y, z take the first, second and third uniforms: lo + u (hi - lo).
  ScriptedEngine s;
  const Eigen::Vector3d p = to_d(random_point_in_box(s, lo, hi));
  EXPECT_LT((p - Eigen::Vector3d(-0.5 + 0.1 * 1.0, 0.1 + 0.5 * 0.2, 0.6 + 0.9 * 0.6)).norm(), tol_metres<S>()) << p.transpose();
  // It fills the box: the extremes come within 1% of its faces.
  EXPECT_LT((mn - to_d(lo)).cwiseAbs().maxCoeff(), 0.01) << mn.transpose();
  EXPECT_LT((mx - to_d(hi)).cwiseAbs().maxCoeff(), 0.01) << mx.transpose();
}

TYPED_TEST(RandomTest, PerturbationsHaveTheRequestedSpread) {
  using S = TypeParam;
  Rng g(406);
  const DualQuat<S> base = to_s<S>(eigen_random_iso(g));
  const double sigma_t = 0.02, sigma_r = 0.1;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), var = Eigen::Vector3d::Zero();
  double mean_angle = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const DualQuat<S> p = perturb(base, g, math::lit<S>(sigma_t), math::lit<S>(sigma_r));
    ASSERT_NEAR(math::to_double(norm(p.real)), 1.0, 10 * tol_unit<S>());
    const Eigen::Vector3d dt = to_d(translation(p)) - to_d(translation(base));
    mean += dt;
    var += dt.cwiseProduct(dt);
    mean_angle += math::to_double(angular_distance(base.real, p.real));
  }
  mean /= kSamples;
  var /= kSamples;
  mean_angle /= kSamples;
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 5 * sigma_t / std::sqrt(double(kSamples))) << mean.transpose();
  // The per-axis standard deviation within 3% (its standard error is 0.5%).
  EXPECT_LT((var.cwiseSqrt().array() / sigma_t - 1.0).abs().maxCoeff(), 0.03) << var.cwiseSqrt().transpose();
  // The angle is |N(0, sigma_r^2)|: mean sigma_r sqrt(2 / pi).
  EXPECT_NEAR(mean_angle, sigma_r * std::sqrt(2.0 / M_PI), 0.03 * sigma_r);
  // No noise, no change.
  const DualQuat<S> same = perturb(base, g, S(0), S(0));
  EXPECT_LT(iso_gap(to_d(same), to_d(base)), tol_metres<S>());
  // The documented draws: 3 normals (translation), 2 uniforms (axis: z = 1 - 2 u1, azimuth
  // 2 pi u2), 1 normal (angle), turning the rotation in the outer frame.
  ScriptedEngine se;
  const DualQuat<S> scripted = perturb(base, se, math::lit<S>(sigma_t), math::lit<S>(sigma_r));
  const Eigen::Isometry3d eb = to_d(base);
  Eigen::Isometry3d want = Eigen::Isometry3d::Identity();
  want.linear() = Eigen::AngleAxisd(1.5 * sigma_r, Eigen::Vector3d(-0.6, 0.0, 0.8)).toRotationMatrix() * eb.linear();
  want.translation() = eb.translation() + sigma_t * Eigen::Vector3d(1.0, -2.0, 0.5);
  EXPECT_LT(iso_gap(to_d(scripted), want), 10 * tol_metres<S>());
  // The Pose overload draws the same values in the same order.
  Rng g1(9), g2(9);
  const DualQuat<S> via_dq = perturb(base, g1, math::lit<S>(sigma_t), math::lit<S>(sigma_r));
  const Pose<S> via_pose = perturb(pose_from_dual_quat(base), g2, math::lit<S>(sigma_t), math::lit<S>(sigma_r));
  EXPECT_LT(iso_gap(to_d(via_dq), to_isometry(cast<double>(via_pose))), tol_metres<S>());
}

TYPED_TEST(RandomTest, RandomRotationAngleIsGaussianAboutAnIsotropicAxis) {
  using S = TypeParam;
  Rng g(407);
  const double sigma = 0.3;
  double mean_axis_z = 0.0, mean_sq_angle = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const AxisAngle<S> aa = to_axis_angle(random_rotation(g, math::lit<S>(sigma)));
    mean_sq_angle += math::to_double(aa.angle) * math::to_double(aa.angle);
    mean_axis_z += math::to_double(aa.axis.z);
  }
  mean_sq_angle /= kSamples;
  mean_axis_z /= kSamples;
  EXPECT_NEAR(std::sqrt(mean_sq_angle), sigma, 0.03 * sigma);
  EXPECT_LT(std::abs(mean_axis_z), 0.02);
}

TYPED_TEST(RandomTest, TheSameSeedGivesTheSameDrawsInADocumentedOrder) {
  using S = TypeParam;
  const Vec3<S> lo{S(-1), S(-1), S(-1)}, hi{S(1), S(1), S(1)};
  Rng a(77), b(77), c(78);
  for (int i = 0; i < 100; ++i) {
    const DualQuat<S> pa = perturb(random_pose(a, lo, hi), a, math::lit<S>(0.01), math::lit<S>(0.05));
    const DualQuat<S> pb = perturb(random_pose(b, lo, hi), b, math::lit<S>(0.01), math::lit<S>(0.05));
    const DualQuat<S> pc = perturb(random_pose(c, lo, hi), c, math::lit<S>(0.01), math::lit<S>(0.05));
    ASSERT_EQ(pa.real.w, pb.real.w);
    ASSERT_EQ(pa.real.x, pb.real.x);
    ASSERT_EQ(pa.dual.y, pb.dual.y);
    ASSERT_EQ(pa.dual.z, pb.dual.z);
    ASSERT_NE(pa.real.x, pc.real.x);
  }
  CountingEngine e;
  (void)random_quat<S>(e);
  EXPECT_EQ(e.uniforms, 3);
  (void)random_pose(e, lo, hi);
  EXPECT_EQ(e.uniforms, 9);
  (void)perturb(DualQuat<S>::identity(), e, S(1), S(1));
  EXPECT_EQ(e.uniforms, 11);
  EXPECT_EQ(e.normals, 4);
}

}  // namespace
}  // namespace mcpl::geometry::testing
