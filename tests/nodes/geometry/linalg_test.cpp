// The small fixed-size linear algebra under the kernels, against Eigen (double).
#include "geometry_test_support.hpp"

namespace mcpl::geometry::testing {
namespace {

template <class S> class LinalgTest : public ::testing::Test {};
TYPED_TEST_SUITE(LinalgTest, Types);

TYPED_TEST(LinalgTest, VectorOperationsMatchEigen) {
  using S = TypeParam;
  Rng g(601);
  for (int i = 0; i < kCases; ++i) {
    const Eigen::Vector3d a = eigen_random_vec(g), b = eigen_random_vec(g);
    const Vec3<S> sa = to_s<S>(a), sb = to_s<S>(b);
    ASSERT_LT((to_d(sa + sb) - (a + b)).norm(), tol_metres<S>());
    ASSERT_LT((to_d(sa - sb) - (a - b)).norm(), tol_metres<S>());
    ASSERT_LT((to_d(-sa) + a).norm(), tol_metres<S>());
    ASSERT_LT((to_d(cross(sa, sb)) - a.cross(b)).norm(), 10 * tol_metres<S>());
    ASSERT_NEAR(math::to_double(dot(sa, sb)), a.dot(b), 10 * tol_metres<S>());
    ASSERT_NEAR(math::to_double(norm(sa)), a.norm(), tol_metres<S>());
    ASSERT_LT((to_d(normalise(sa)) - a.normalized()).norm(), 10 * tol_unit<S>());
  }
  // Too short to have a direction: the fallback.
  const Vec3<S> fallback{S(0), S(1), S(0)};
  const Vec3<S> n = normalise(Vec3<S>{}, fallback);
  EXPECT_EQ(n.y, S(1));
  EXPECT_EQ(normalise(Vec3<S>{}).x, S(1));
  // Just long enough: normalised, not replaced.
  const Vec3<S> small{S(0), S(0), math::lit<S>(1e-3)};
  EXPECT_NEAR(math::to_double(normalise(small).z), 1.0, tol_unit<S>());
}

TYPED_TEST(LinalgTest, MatrixProductsMatchEigen) {
  using S = TypeParam;
  Rng g(602);
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix3d a, b;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = g.uniform(-1, 1), b(r, c) = g.uniform(-1, 1);
    const Eigen::Vector3d v = eigen_random_vec(g);
    const Mat3<S> sa = cast<S>(mat3_from_eigen(a)), sb = cast<S>(mat3_from_eigen(b));
    ASSERT_LT((to_eigen(cast<double>(sa * sb)) - a * b).cwiseAbs().maxCoeff(), 10 * tol_unit<S>());
    ASSERT_LT((to_eigen(cast<double>(transpose(sa))) - a.transpose()).cwiseAbs().maxCoeff(), tol_unit<S>());
    ASSERT_LT((to_d(sa * to_s<S>(v)) - a * v).norm(), 10 * tol_metres<S>());
    Eigen::Matrix4d c, d;
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) c(r, k) = g.uniform(-1, 1), d(r, k) = g.uniform(-1, 1);
    const Mat4<S> sc = cast<S>(mat4_from_eigen(c)), sd = cast<S>(mat4_from_eigen(d));
    ASSERT_LT((to_eigen(cast<double>(sc * sd)) - c * d).cwiseAbs().maxCoeff(), 10 * tol_unit<S>());
  }
  EXPECT_EQ((to_eigen(cast<double>(Mat3<S>::identity())) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((to_eigen(cast<double>(Mat4<S>::identity())) - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace mcpl::geometry::testing
