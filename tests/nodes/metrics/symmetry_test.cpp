// Continuous symmetry axes: the shipped tools' bodies of revolution (data/tools generates the
// screwdriver's and the flashlight's parts by revolving a profile about z, then turns z to x)
// and the flat or jointed ones, and primitives made here.
#include <gtest/gtest.h>

#include <chrono>
#include <numbers>

#include "mcpl/metrics/symmetry.hpp"
#include "test_util.hpp"

namespace mcpl::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

// Distance of point from the line through p along unit d.
double off_line(const Eigen::Vector3d& point, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  const Eigen::Vector3d v = point - p;
  return (v - v.dot(d) * d).norm();
}

TEST(Symmetry, ScrewdriverAndFlashlightPartsTurnAboutTheirX) {
  for (const char* name : {"screwdriver", "flashlight"})
    for (const auto& part : test::tool(name).parts()) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto axis = detect_symmetry_axis(part.mesh);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ASSERT_TRUE(axis.has_value()) << part.name;
      // The generator's axis: x through the frame's origin (the profile is revolved about z,
      // then z_to_x()).
      EXPECT_GT(axis->direction.x(), std::cos(0.1 * kPi / 180)) << part.name << ": " << axis->direction.transpose();
      EXPECT_LT(off_line(Eigen::Vector3d::Zero(), axis->point, axis->direction), 1e-4) << part.name;
      EXPECT_LE(axis->deviation, axis->tolerance);
      EXPECT_GT(axis->tolerance, 0);
      std::printf("%-20s deviation %.3f mm, tolerance %.3f mm, %.1f ms\n", part.name.c_str(), 1e3 * axis->deviation,
                  1e3 * axis->tolerance, ms);
    }
}

TEST(Symmetry, ClampAndPliersPartsHaveNone) {
  for (const char* name : {"clamp", "grey_pliers", "red_pliers", "longnose_pliers"})
    for (const auto& part : test::tool(name).parts()) {
      const auto axis = detect_symmetry_axis(part.mesh);
      EXPECT_FALSE(axis.has_value()) << part.name << ": " << axis->direction.transpose();
    }
}

TEST(Symmetry, FacetedCylinderAnywhere) {
  model::Mesh cylinder = model::make_cylinder(0.02, 0.1, 32);
  auto axis = detect_symmetry_axis(cylinder);
  ASSERT_TRUE(axis.has_value());
  EXPECT_NEAR(axis->direction.z(), 1, 1e-9);
  EXPECT_LT(axis->point.norm(), 1e-6);
  EXPECT_LT(axis->deviation, 0.05 * axis->tolerance);  // 32 facets are far from the tolerance

  // Moved and turned: the axis follows, whichever candidate found it.
  const Eigen::Isometry3d m = test::pose(0.3, -0.7, 1.1, {0.05, -0.02, 0.4});
  cylinder.transform(m);
  axis = detect_symmetry_axis(cylinder);
  ASSERT_TRUE(axis.has_value());
  EXPECT_GT(std::abs(axis->direction.dot(m.linear() * Eigen::Vector3d::UnitZ())), std::cos(1e-4));
  EXPECT_LT(off_line(m.translation(), axis->point, axis->direction), 1e-6);

  // A squat cylinder, a disc, too.
  axis = detect_symmetry_axis(model::make_cylinder(0.05, 0.01, 32));
  ASSERT_TRUE(axis.has_value());
  EXPECT_NEAR(axis->direction.z(), 1, 1e-9);
}

TEST(Symmetry, DiscreteSymmetriesAreNotContinuous) {
  // A cube (isotropic second moments: the frame axes are the candidates), a square bar (4-fold
  // about x), a flat bar like the clamp's (2-fold): none is a body of revolution.
  EXPECT_FALSE(detect_symmetry_axis(model::make_box({0.05, 0.05, 0.05})).has_value());
  EXPECT_FALSE(detect_symmetry_axis(model::make_box({0.2, 0.02, 0.02})).has_value());
  EXPECT_FALSE(detect_symmetry_axis(model::make_box({0.3, 0.019, 0.0065})).has_value());
  // A hexagonal prism is within the tolerance (as the screwdriver's hexagonal shaft is): at
  // the default 10 % its deviation is about 0.06 of its RMS radius. A stricter tolerance
  // rejects it, and keeps the 32-faceted cylinder.
  EXPECT_TRUE(detect_symmetry_axis(model::make_cylinder(0.02, 0.1, 6)).has_value());
  SymmetryOptions strict;
  strict.relative_tolerance = 0.03;
  EXPECT_FALSE(detect_symmetry_axis(model::make_cylinder(0.02, 0.1, 6), strict).has_value());
  EXPECT_TRUE(detect_symmetry_axis(model::make_cylinder(0.02, 0.1, 32), strict).has_value());
}

TEST(Symmetry, SphereHasAnAxis) {
  const auto axis = detect_symmetry_axis(model::make_sphere(0.03, 32));
  ASSERT_TRUE(axis.has_value());
  EXPECT_LT(axis->point.norm(), 1e-6);
}

TEST(Symmetry, DeviationGrowsWithTheShape) {
  // An elliptic cylinder's deviation under a quarter turn grows with its eccentricity.
  const model::Mesh round = model::make_cylinder(0.02, 0.1, 64);
  model::Mesh oval = round;
  oval.transform(Eigen::Isometry3d::Identity(), {1.0, 0.5, 1.0});
  const SurfaceIndex ri(round), oi(oval);
  const auto rs = sample_surface(round, 1000), os = sample_surface(oval, 1000);
  const double r = rotation_deviation(ri, rs, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), kPi / 2);
  const double o = rotation_deviation(oi, os, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), kPi / 2);
  EXPECT_LT(r, 1e-4);
  EXPECT_GT(o, 0.002);
  EXPECT_FALSE(detect_symmetry_axis(oval).has_value());
}

TEST(Symmetry, EmptyMeshIsRejected) {
  EXPECT_THROW(detect_symmetry_axis(model::Mesh{}), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::metrics
