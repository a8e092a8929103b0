// Dual quaternion and SE(3) pose kernels against Eigen::Isometry3d (double) on random inputs,
// for float and double: products, point transforms, inverse, conjugates, normalisation,
// matrices, the [x, y, z, qw, qx, qy, qz] layout, screw parameters and the distance.
#include "geometry_test_support.hpp"

namespace mcpl::geometry::testing {
namespace {

template <class S> class DualQuatTest : public ::testing::Test {};
TYPED_TEST_SUITE(DualQuatTest, Types);

TYPED_TEST(DualQuatTest, TransformOfAPointMatchesIsometry) {
  using S = TypeParam;
  Rng g(201);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d t = eigen_random_iso(g);
    const Eigen::Vector3d p = eigen_random_vec(g);
    const DualQuat<S> q = to_s<S>(t);
    ASSERT_LT((to_d(transform(q, to_s<S>(p))) - t * p).norm(), tol_metres<S>()) << "case " << i;
    ASSERT_LT((to_d(translation(q)) - t.translation()).norm(), tol_metres<S>()) << "case " << i;
    ASSERT_LT((to_d(transform_vector(q, to_s<S>(p))) - t.linear() * p).norm(), tol_metres<S>()) << "case " << i;
    // The same with the Pose type.
    const Pose<S> ps = pose_from_dual_quat(q);
    ASSERT_LT((to_d(transform(ps, to_s<S>(p))) - t * p).norm(), tol_metres<S>()) << "case " << i;
  }
}

TYPED_TEST(DualQuatTest, PointTransformIsTheSandwichWithTheCombinedConjugate) {
  using S = TypeParam;
  Rng g(202);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d t = eigen_random_iso(g);
    const Eigen::Vector3d p = eigen_random_vec(g);
    const DualQuat<S> q = to_s<S>(t);
    // (1 + eps p) -> q (1 + eps p) combined_conjugate(q) = 1 + eps p'.
    const DualQuat<S> point{Quat<S>::identity(), Quat<S>::pure(to_s<S>(p))};
    const DualQuat<S> moved = q * point * combined_conjugate(q);
    ASSERT_LT((to_d(moved.dual.vec()) - t * p).norm(), tol_metres<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(moved.real.w), 1.0, tol_unit<S>());
    ASSERT_NEAR(math::to_double(moved.dual.w), 0.0, tol_metres<S>());
  }
  // The dual conjugate of a translation is the opposite translation; the quaternion conjugate
  // of a unit dual quaternion is its inverse.
  const Vec3<S> tv{math::lit<S>(0.3), math::lit<S>(-1.2), math::lit<S>(2.0)};
  EXPECT_LT((to_d(translation(dual_conjugate(from_translation(tv)))) + to_d(tv)).norm(), tol_metres<S>());
  const DualQuat<S> q = to_s<S>(eigen_random_iso(g));
  EXPECT_LT(iso_gap(to_d(conjugate(q) * q), Eigen::Isometry3d::Identity()), tol_metres<S>());
}

TYPED_TEST(DualQuatTest, ProductIsCompositionRightToLeft) {
  using S = TypeParam;
  Rng g(203);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g), b = eigen_random_iso(g);
    const DualQuat<S> qa = to_s<S>(a), qb = to_s<S>(b);
    ASSERT_LT(iso_gap(to_d(qa * qb), a * b), tol_metres<S>()) << "case " << i;
    const Eigen::Vector3d p = eigen_random_vec(g);
    ASSERT_LT((to_d(transform(qa * qb, to_s<S>(p))) - a * (b * p)).norm(), tol_metres<S>()) << "case " << i;
    // Pose composes the same way.
    const Pose<S> pa = pose_from_dual_quat(qa), pb = pose_from_dual_quat(qb);
    ASSERT_LT(iso_gap(to_isometry(cast<double>(pa * pb)), a * b), tol_metres<S>()) << "case " << i;
  }
}

TYPED_TEST(DualQuatTest, InverseMatchesIsometryInverse) {
  using S = TypeParam;
  Rng g(204);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const DualQuat<S> q = to_s<S>(a);
    ASSERT_LT(iso_gap(to_d(inverse(q)), a.inverse()), tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_d(q * inverse(q)), Eigen::Isometry3d::Identity()), tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_isometry(cast<double>(inverse(pose_from_dual_quat(q)))), a.inverse()), tol_metres<S>());
  }
}

TYPED_TEST(DualQuatTest, NormaliseRestoresTheUnitConstraints) {
  using S = TypeParam;
  Rng g(205);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const DualQuat<S> q = to_s<S>(a);
    // Scale it and push its dual part along its real part: off the unit manifold.
    const S scale = math::lit<S>(0.2 + 3.0 * g.uniform());
    const S drift = math::lit<S>(g.uniform(-0.5, 0.5));
    DualQuat<S> off = scale * q;
    off.dual = off.dual + drift * off.real;
    const DualQuat<S> n = normalise(off);
    ASSERT_NEAR(math::to_double(norm(n.real)), 1.0, tol_unit<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(dot(n.real, n.dual)), 0.0, tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_d(n), a), tol_metres<S>()) << "case " << i;
  }
  const DualQuat<S> z = normalise(DualQuat<S>{Quat<S>::zero(), Quat<S>::zero()});
  EXPECT_EQ(z.real.w, S(1));
  EXPECT_EQ(z.dual.x, S(0));
}

TYPED_TEST(DualQuatTest, MatricesMatchIsometryAndRoundTrip) {
  using S = TypeParam;
  Rng g(206);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const DualQuat<S> q = to_s<S>(a);
    const Mat4<S> m = to_matrix(q);
    ASSERT_LT((to_eigen(cast<double>(m)) - a.matrix()).cwiseAbs().maxCoeff(), tol_metres<S>()) << "case " << i;
    // Matrix -> dual quaternion reads the rotation and translation back (up to sign).
    const DualQuat<S> back = dual_quat_from_matrix(cast<S>(mat4_from_eigen(Eigen::Matrix4d(a.matrix()))));
    ASSERT_LT(iso_gap(to_d(back), a), 10 * tol_metres<S>()) << "case " << i;
    ASSERT_LT(quat_gap_up_to_sign(to_d(back.real), to_d(q.real)), 10 * tol_unit<S>()) << "case " << i;
    // Pose <-> matrix, and the Eigen interop in both directions.
    ASSERT_LT(iso_gap(to_isometry(cast<double>(pose_from_matrix(m))), a), 10 * tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_d(dual_quat_from_isometry(a)), a), tol_metres<double>()) << "case " << i;
    const Eigen::Transform<S, 3, Eigen::Isometry> as = a.cast<S>();
    ASSERT_LT(iso_gap(to_isometry(cast<double>(pose_from_isometry(as))), a), 10 * tol_metres<S>()) << "case " << i;
  }
  // Eigen's matrix product and ours agree.
  const Eigen::Isometry3d a = eigen_random_iso(g), b = eigen_random_iso(g);
  const Mat4<S> ab = to_matrix(to_s<S>(a)) * to_matrix(to_s<S>(b));
  EXPECT_LT((to_eigen(cast<double>(ab)) - (a * b).matrix()).cwiseAbs().maxCoeff(), tol_metres<S>());
}

TYPED_TEST(DualQuatTest, Pose7LayoutRoundTripsAndMatchesEigen) {
  using S = TypeParam;
  Rng g(207);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Quaterniond r = eigen_random_quat(g);
    const Eigen::Vector3d t = eigen_random_vec(g);
    // [x, y, z, qw, qx, qy, qz], the quaternion stored unnormalised as files may hold it.
    const double k = 0.5 + g.uniform();
    const S p[7] = {math::lit<S>(t.x()), math::lit<S>(t.y()), math::lit<S>(t.z()), math::lit<S>(k * r.w()),
                    math::lit<S>(k * r.x()), math::lit<S>(k * r.y()), math::lit<S>(k * r.z())};
    const Eigen::Isometry3d want = Eigen::Translation3d(t) * r;
    const DualQuat<S> q = dual_quat_from_pose7(p);
    ASSERT_LT(iso_gap(to_d(q), want), tol_metres<S>()) << "case " << i;
    ASSERT_LT(iso_gap(to_isometry(cast<double>(pose_from_pose7(p))), want), tol_metres<S>()) << "case " << i;
    S out[7];
    to_pose7(q, out);
    for (int j = 0; j < 3; ++j) ASSERT_NEAR(math::to_double(out[j]), t[j], tol_metres<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(out[3]), r.w(), tol_unit<S>());
    ASSERT_NEAR(math::to_double(out[4]), r.x(), tol_unit<S>());
    ASSERT_NEAR(math::to_double(out[5]), r.y(), tol_unit<S>());
    ASSERT_NEAR(math::to_double(out[6]), r.z(), tol_unit<S>());
    S out2[7];
    to_pose7(pose_from_pose7(p), out2);
    for (int j = 0; j < 7; ++j) ASSERT_NEAR(math::to_double(out2[j]), math::to_double(out[j]), tol_metres<S>());
  }
}

TYPED_TEST(DualQuatTest, ScrewParametersDescribeTheMotion) {
  using S = TypeParam;
  Rng g(208);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const DualQuat<S> q = to_s<S>(a);
    const Screw<S> sc = to_screw(q);
    // Angle and axis those of Eigen's AngleAxis; displacement the translation along the axis.
    const Eigen::AngleAxisd aa(a.linear());
    const Eigen::Vector3d l = to_d(sc.axis), m = to_d(sc.moment);
    ASSERT_NEAR(math::to_double(sc.angle), aa.angle(), 10 * tol_unit<S>()) << "case " << i;
    ASSERT_LT((l - aa.axis()).norm(), 1e2 * tol_unit<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(sc.displacement), a.translation().dot(aa.axis()), 1e2 * tol_metres<S>()) << "case " << i;
    ASSERT_NEAR(m.dot(l), 0.0, 1e2 * tol_metres<S>()) << "case " << i;
    // The point of the axis nearest the origin, l x m, only slides along the axis.
    const Eigen::Vector3d p = l.cross(m);
    ASSERT_LT((a * p - (p + math::to_double(sc.displacement) * l)).norm(), 1e2 * tol_metres<S>()) << "case " << i;
    // And back.
    ASSERT_LT(iso_gap(to_d(from_screw(sc)), a), 10 * tol_metres<S>()) << "case " << i;
    // q and -q have the same screw.
    const Screw<S> neg = to_screw(-q);
    ASSERT_NEAR(math::to_double(neg.angle), math::to_double(sc.angle), tol_unit<S>());
    ASSERT_LT((to_d(neg.moment) - m).norm(), tol_metres<S>());
  }
  // A pure translation: axis along it through the origin, angle 0, displacement its length.
  const Vec3<S> t{math::lit<S>(0.3), math::lit<S>(0.0), math::lit<S>(-0.4)};
  const Screw<S> pt = to_screw(from_translation(t));
  EXPECT_EQ(pt.angle, S(0));
  EXPECT_NEAR(math::to_double(pt.displacement), 0.5, tol_metres<S>());
  EXPECT_LT((to_d(pt.axis) - Eigen::Vector3d(0.6, 0.0, -0.8)).norm(), tol_unit<S>());
  EXPECT_LT(to_d(pt.moment).norm(), tol_metres<S>());
  EXPECT_LT(iso_gap(to_d(from_screw(pt)), to_d(from_translation(t))), tol_metres<S>());
  // A rotation about the line through (0, 1, 0) along z, with a slide of 0.2 along it.
  const Eigen::Isometry3d known = Eigen::Translation3d(0, 1, 0.2) * Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()) *
                                  Eigen::Translation3d(0, -1, 0);
  const Screw<S> ks = to_screw(to_s<S>(known));
  EXPECT_NEAR(math::to_double(ks.angle), 0.8, 10 * tol_unit<S>());
  EXPECT_NEAR(math::to_double(ks.displacement), 0.2, 10 * tol_metres<S>());
  EXPECT_LT((to_d(ks.axis) - Eigen::Vector3d::UnitZ()).norm(), 10 * tol_unit<S>());
  EXPECT_LT((to_d(ks.moment) - Eigen::Vector3d(0, 1, 0).cross(Eigen::Vector3d::UnitZ())).norm(), 10 * tol_metres<S>());
}

TYPED_TEST(DualQuatTest, DistanceIsZeroSymmetricAndBlindToTheSign) {
  using S = TypeParam;
  Rng g(209);
  const S w = math::lit<S>(0.25);
  for (int i = 0; i < kCases; ++i) {
    const DualQuat<S> a = to_s<S>(eigen_random_iso(g)), b = to_s<S>(eigen_random_iso(g));
    const DualQuat<S> c = to_s<S>(eigen_random_iso(g));
    const double ab = math::to_double(distance(a, b, w));
    ASSERT_NEAR(math::to_double(distance(a, a, w)), 0.0, 10 * tol_unit<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(distance(b, a, w)), ab, 10 * tol_metres<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(distance(a, -b, w)), ab, 10 * tol_metres<S>()) << "case " << i;
    ASSERT_NEAR(math::to_double(distance(-a, b, w)), ab, 10 * tol_metres<S>()) << "case " << i;
    ASSERT_GT(ab, 0.0);
    // A metric: the triangle inequality.
    ASSERT_LE(ab, math::to_double(distance(a, c, w)) + math::to_double(distance(c, b, w)) + 10 * tol_metres<S>());
    // Against Eigen: translation gap + w * angular distance.
    const Eigen::Isometry3d ea = to_d(a), eb = to_d(b);
    const double want = (ea.translation() - eb.translation()).norm() +
                        0.25 * Eigen::Quaterniond(ea.linear()).angularDistance(Eigen::Quaterniond(eb.linear()));
    ASSERT_NEAR(ab, want, 10 * tol_metres<S>()) << "case " << i;
    // Pose gives the same.
    ASSERT_NEAR(math::to_double(distance(pose_from_dual_quat(a), pose_from_dual_quat(b), w)), ab, 10 * tol_metres<S>());
  }
}

TYPED_TEST(DualQuatTest, DistanceOfKnownOffsets) {
  using S = TypeParam;
  Rng g(210);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d a = eigen_random_iso(g);
    const Eigen::Vector3d dir = eigen_random_unit(g);
    // Moved by 0.3 m in the outer frame: translation 0.3, rotation 0.
    const Eigen::Isometry3d moved = Eigen::Translation3d(0.3 * dir) * a;
    const PoseError<S> e1 = pose_error(to_s<S>(a), to_s<S>(moved));
    ASSERT_NEAR(math::to_double(e1.translation), 0.3, tol_metres<S>());
    ASSERT_NEAR(math::to_double(e1.rotation), 0.0, 10 * tol_unit<S>());
    // Turned by 0.7 rad about its own origin: rotation 0.7, translation 0.
    const Eigen::Isometry3d turned = a * Eigen::AngleAxisd(0.7, dir);
    const PoseError<S> e2 = pose_error(to_s<S>(a), to_s<S>(turned));
    ASSERT_NEAR(math::to_double(e2.translation), 0.0, tol_metres<S>());
    ASSERT_NEAR(math::to_double(e2.rotation), 0.7, 10 * tol_unit<S>());
    // Both, weighted: 0.3 + 2 * 0.7.
    const Eigen::Isometry3d both = Eigen::Translation3d(0.3 * dir) * a * Eigen::AngleAxisd(0.7, dir);
    ASSERT_NEAR(math::to_double(distance(to_s<S>(a), to_s<S>(both), math::lit<S>(2.0))), 1.7, 10 * tol_unit<S>());
    // A turn of 1.5 pi is a turn of 0.5 pi the other way; a half turn is pi.
    const Eigen::Isometry3d far = a * Eigen::AngleAxisd(1.5 * M_PI, dir);
    ASSERT_NEAR(math::to_double(pose_error(to_s<S>(a), to_s<S>(far)).rotation), 0.5 * M_PI, 10 * tol_unit<S>());
    const Eigen::Isometry3d half = a * Eigen::AngleAxisd(M_PI, dir);
    ASSERT_NEAR(math::to_double(pose_error(to_s<S>(a), to_s<S>(half)).rotation), M_PI, 10 * tol_unit<S>());
  }
  // A tiny rotation is measured accurately (atan2, not acos of a dot product near 1).
  const DualQuat<S> a = to_s<S>(eigen_random_iso(g));
  const double tiny_angle = std::is_same_v<S, float> ? 1e-3 : 1e-7;
  const DualQuat<S> b = a * from_rotation(quat_from_axis_angle(Vec3<S>{S(0), S(0), S(1)}, math::lit<S>(tiny_angle)));
  EXPECT_NEAR(math::to_double(pose_error(a, b).rotation), tiny_angle, 1e-2 * tiny_angle);
}

}  // namespace
}  // namespace mcpl::geometry::testing
