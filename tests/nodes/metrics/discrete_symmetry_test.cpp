// Discrete symmetry groups: the shipped tools' parts (data/tools/src/*.cpp builds them; only the
// clamp's bar is symmetric under proper rotations by construction) and primitives made here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <numbers>

#include "mcpl/metrics/symmetry.hpp"
#include "test_util.hpp"

namespace mcpl::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Quaterniond q(a.transpose() * b);
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w())) * 180 / kPi;
}

bool contains(const std::vector<Eigen::Matrix3d>& group, const Eigen::Matrix3d& r) {
  return std::any_of(group.begin(), group.end(), [&](const Eigen::Matrix3d& e) { return angle_deg(e, r) < 1e-3; });
}

Eigen::Matrix3d half_turn(int axis) { return Eigen::AngleAxisd(kPi, Eigen::Vector3d::Unit(axis)).toRotationMatrix(); }

// Identity first, closed under composition, and every element maps the surface onto itself.
void expect_group(const model::Mesh& mesh, const SymmetryGroup& g, const char* what) {
  ASSERT_FALSE(g.rotations.empty()) << what;
  EXPECT_LT(angle_deg(g.rotations.front(), Eigen::Matrix3d::Identity()), 1e-12) << what;
  for (const auto& a : g.rotations) {
    EXPECT_LT((a.transpose() * a - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9) << what;
    EXPECT_NEAR(a.determinant(), 1, 1e-9) << what;
    for (const auto& b : g.rotations) EXPECT_TRUE(contains(g.rotations, a * b)) << what;
  }
  const SurfaceIndex index(mesh);
  const auto samples = sample_surface(mesh, 400);
  const double diagonal = index.bounds().diagonal().norm();
  for (const auto& r : g.rotations) {
    double worst = 0;
    for (const auto& s : samples) worst = std::max(worst, index.distance(g.point + r * (s - g.point)));
    EXPECT_LT(worst, 1e-5 * diagonal) << what << ": an element moves the surface by " << worst;
  }
}

TEST(DiscreteSymmetry, ShippedToolParts) {
  for (const char* name : {"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"})
    for (const auto& part : test::tool(name).parts()) {
      const SurfaceIndex index(part.mesh);
      const auto samples = sample_surface(part.mesh, 1500);
      const auto moments = surface_moments(part.mesh);
      const std::clock_t c0 = std::clock();
      const SymmetryGroup g = detect_symmetry_group(index, moments, samples);
      const double cpu_ms = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      // The nearest miss, measured in full (the detection stops early): the larger of the two
      // ratios to the tolerances, over the rejected half turns (the 3-, 4- and 6-fold turns of
      // these parts move points centimetres off the surface, slow to measure without a cap).
      double nearest = std::numeric_limits<double>::infinity();
      const DiscreteTurn* nearest_turn = nullptr;
      for (const auto& t : g.tested) {
        if (t.accepted || t.order != 2) continue;
        const double angle = 2 * kPi / t.order;
        const double mean = rotation_deviation(index, samples, t.axis, g.point, angle) / t.tolerance;
        const double max = rotation_max_deviation(index, samples, t.axis, g.point, angle) / t.max_tolerance;
        if (std::max(mean, max) < nearest) nearest = std::max(mean, max), nearest_turn = &t;
      }
      std::printf("%-28s %-24s order %zu, %5.1f ms CPU", part.name.c_str(), g.description.c_str(), g.rotations.size(), cpu_ms);
      if (nearest_turn)
        std::printf("; nearest miss C%d about (%.2f, %.2f, %.2f): %.1fx its tolerance", nearest_turn->order,
                    nearest_turn->axis.x(), nearest_turn->axis.y(), nearest_turn->axis.z(), nearest);
      std::printf("\n");
      // (The time is printed, not judged: speed belongs in bench/, and sanitizer builds are 5x slower.)
      expect_group(part.mesh, g, part.name.c_str());
      // Every rejected turn is rejected by a margin (the nearest, flashlight_base's end-over-end
      // turn, is 3.1x the maximum's tolerance).
      if (nearest_turn) {
        EXPECT_GT(nearest, 2.0) << part.name;
      }

      const std::string tool = name;
      if (part.name == "clamp_bar") {
        // A centred 19 x 6.5 mm section swept straight along x with equal end fillets: the three
        // half turns about the frame axes (through the centre, the frame's origin).
        ASSERT_EQ(g.rotations.size(), 4u) << g.description;
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(contains(g.rotations, half_turn(k))) << k;
        EXPECT_LT(g.point.norm(), 1e-6);
        EXPECT_EQ(g.description, "D2 (C2 about x, y, z)");
        EXPECT_FALSE(g.axis.has_value());
      } else if (tool == "screwdriver" || tool == "flashlight") {
        // Bodies of revolution about x whose two ends differ (dome and taper; blade and hexagonal
        // end; tail switch and open front; reflector and bezel): no half turn perpendicular.
        ASSERT_TRUE(g.axis.has_value()) << part.name;
        EXPECT_EQ(g.rotations.size(), 1u) << g.description;
        EXPECT_EQ(g.description, "continuous about x");
      } else {
        // The clamp's jaws (the pad 4 mm proud of one face, the back tapering), its handle (grip
        // and trigger), the pliers' pinches (jaw on one side, boss on top, the lap joint) and
        // handles (bowed, the lap joint at one end): no proper rotation maps them onto themselves
        // (the jaws and handles are mirror-symmetric in z, which is not a rotation).
        EXPECT_EQ(g.rotations.size(), 1u) << part.name << ": " << g.description;
        EXPECT_EQ(g.description, "none");
      }
    }
}

TEST(DiscreteSymmetry, BoxOfThreeSidesIsD2) {
  const model::Mesh box = model::make_box({0.1, 0.04, 0.02});
  const SymmetryGroup g = detect_symmetry_group(box);
  ASSERT_EQ(g.rotations.size(), 4u) << g.description;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(contains(g.rotations, half_turn(k)));
  EXPECT_EQ(g.description, "D2 (C2 about x, y, z)");
  expect_group(box, g, "box");

  // Moved and turned: the frame axes are no longer the box's, the principal axes find them.
  model::Mesh moved = box;
  const Eigen::Isometry3d m = test::pose(0.3, -0.7, 1.1, {0.05, -0.02, 0.4});
  moved.transform(m);
  const SymmetryGroup h = detect_symmetry_group(moved);
  ASSERT_EQ(h.rotations.size(), 4u) << h.description;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(contains(h.rotations, m.linear() * half_turn(k) * m.linear().transpose()));
  EXPECT_LT((h.point - m.translation()).norm(), 1e-6);
  expect_group(moved, h, "moved box");
}

TEST(DiscreteSymmetry, CubeIsTheFullGroupOf24) {
  const model::Mesh cube = model::make_box({0.05, 0.05, 0.05});
  const SymmetryGroup g = detect_symmetry_group(cube);
  // Found: the quarter turns about x, y, z; the closure adds the half turns about the face
  // diagonals and the third turns about the body diagonals.
  ASSERT_EQ(g.rotations.size(), 24u) << g.description;
  EXPECT_EQ(g.description, "O (cube, 24)");
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(contains(g.rotations, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::Unit(k)).toRotationMatrix()));
  EXPECT_TRUE(contains(g.rotations, Eigen::AngleAxisd(2 * kPi / 3, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix()));
  EXPECT_TRUE(contains(g.rotations, Eigen::AngleAxisd(kPi, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix()));
  expect_group(cube, g, "cube");
}

TEST(DiscreteSymmetry, SquareBarAndTriangularPrism) {
  // Square section: C4 about x and four half turns perpendicular (y, z and the diagonals).
  const model::Mesh bar = model::make_box({0.2, 0.02, 0.02});
  SymmetryGroup g = detect_symmetry_group(bar);
  EXPECT_EQ(g.rotations.size(), 8u) << g.description;
  EXPECT_EQ(g.description, "D4 (C4 about x, 4 C2 perpendicular)");
  EXPECT_TRUE(contains(g.rotations, Eigen::AngleAxisd(kPi, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix()));
  expect_group(bar, g, "square bar");
  // A triangular prism (3 segments, not a body of revolution at 10 %): C3 about z, half turns about x and
  // the other two vertex axes.
  const model::Mesh prism = model::make_cylinder(0.02, 0.1, 3);
  g = detect_symmetry_group(prism);
  EXPECT_FALSE(g.axis.has_value());
  EXPECT_EQ(g.rotations.size(), 6u) << g.description;
  EXPECT_EQ(g.description.substr(0, 2), "D3") << g.description;
  expect_group(prism, g, "triangular prism");
}

TEST(DiscreteSymmetry, AsymmetricShapesHaveOnlyTheIdentity) {
  // An L: a long and a short leg.
  model::Mesh l = model::make_box({0.10, 0.02, 0.02});
  model::Mesh leg = model::make_box({0.02, 0.06, 0.02});
  leg.transform(Eigen::Isometry3d(Eigen::Translation3d(0.04, 0.04, 0)));
  l.append(leg);
  SymmetryGroup g = detect_symmetry_group(l);
  EXPECT_EQ(g.rotations.size(), 1u) << g.description;
  EXPECT_EQ(g.description, "none");
  // A box with a small block on one face, off centre: 4 mm proud over a tenth of the length.
  model::Mesh bumped = model::make_box({0.1, 0.04, 0.02});
  model::Mesh bump = model::make_box({0.01, 0.01, 0.004});
  bump.transform(Eigen::Isometry3d(Eigen::Translation3d(0.03, 0, 0.012)));
  bumped.append(bump);
  g = detect_symmetry_group(bumped);
  EXPECT_EQ(g.rotations.size(), 1u) << g.description;
  // The same block centred on the face keeps the half turn about z (the face's normal).
  model::Mesh centred = model::make_box({0.1, 0.04, 0.02});
  bump = model::make_box({0.01, 0.01, 0.004});
  bump.transform(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.012)));
  centred.append(bump);
  g = detect_symmetry_group(centred);
  EXPECT_EQ(g.rotations.size(), 2u) << g.description;
  EXPECT_EQ(g.description, "C2 about z");
}

TEST(DiscreteSymmetry, BodiesOfRevolutionKeepTheirAxis) {
  // A plain cylinder also turns end over end; a cylinder with a cap on one end does not.
  const model::Mesh cylinder = model::make_cylinder(0.02, 0.1, 32);
  SymmetryGroup g = detect_symmetry_group(cylinder);
  ASSERT_TRUE(g.axis.has_value());
  EXPECT_EQ(g.rotations.size(), 2u);
  EXPECT_EQ(g.description, "continuous about z, C2 about x");
  EXPECT_NEAR(std::abs(g.rotations[1](2, 2)), 1, 1e-12);  // the flip turns z into -z
  EXPECT_NEAR(g.rotations[1](2, 2), -1, 1e-12);
  expect_group(cylinder, g, "cylinder");
  model::Mesh capped = cylinder;
  model::Mesh cap = model::make_cylinder(0.012, 0.01, 32);
  cap.transform(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.055)));
  capped.append(cap);
  g = detect_symmetry_group(capped);
  ASSERT_TRUE(g.axis.has_value());
  EXPECT_EQ(g.rotations.size(), 1u) << g.description;
  EXPECT_EQ(g.description, "continuous about z");
}

TEST(DiscreteSymmetry, OptionsAndDescriptions) {
  SymmetryOptions off;
  off.discrete = false;
  const SymmetryGroup g = detect_symmetry_group(model::make_box({0.1, 0.04, 0.02}), off);
  EXPECT_EQ(g.rotations.size(), 1u);
  EXPECT_TRUE(g.tested.empty());
  EXPECT_EQ(describe_symmetry({Eigen::Matrix3d::Identity()}), "none");
  EXPECT_EQ(describe_symmetry({Eigen::Matrix3d::Identity(), half_turn(1)}), "C2 about y");
  const Eigen::Vector3d tilted = Eigen::Vector3d(1, 2, 2) / 3;
  EXPECT_EQ(describe_symmetry({Eigen::Matrix3d::Identity(), Eigen::AngleAxisd(kPi, tilted).toRotationMatrix()}),
            "C2 about (0.333, 0.667, 0.667)");
  const auto [axis, angle] = rotation_axis_angle(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  EXPECT_NEAR(axis.z(), 1, 1e-12);  // canonical sign: the axis up to sign
  EXPECT_NEAR(angle, kPi / 2, 1e-12);
  EXPECT_THROW(detect_symmetry_group(model::Mesh{}), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::metrics
