// Pose errors: zero for the truth, known offsets and rotations, the symmetric forms, and the
// errors for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "mcpl/metrics/errors.hpp"
#include "test_util.hpp"

namespace mcpl::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

const PartModelInfo& info(const std::string& tool, const std::string& part) {
  static std::map<std::string, PartModelInfo> cache;
  auto it = cache.find(part);
  if (it == cache.end()) it = cache.emplace(part, make_part_model_info(test::tool(tool).part(part))).first;
  return it->second;
}

const Eigen::Isometry3d kTruth = test::pose(0.4, -0.3, 2.0, {0.05, -0.1, 0.7});

TEST(PartModelInfo, IsPreparedFromThePart) {
  const PartModelInfo& h = info("screwdriver", "screwdriver_handle");
  EXPECT_EQ(h.name, "screwdriver_handle");
  EXPECT_EQ(h.samples.size(), 1500u);
  ASSERT_TRUE(h.symmetry.has_value());
  EXPECT_NEAR(h.centre.y(), 0, 1e-4);  // the centroid lies on the axis
  EXPECT_NEAR(h.centre.z(), 0, 1e-4);
  EXPECT_LT(h.centre.x(), 0);          // the handle lies behind the frame (x < 0)
  EXPECT_NEAR(h.diameter, 0.1077, 0.001);
  EXPECT_FALSE(info("clamp", "clamp_bar").symmetry.has_value());
  EXPECT_EQ(make_model_info(test::tool("red_pliers")).size(), 4u);
  PartInfoOptions o;
  o.detect_symmetry = false;
  o.samples = 300;
  const PartModelInfo plain = make_part_model_info(test::tool("flashlight").part("flashlight_light"), o);
  EXPECT_FALSE(plain.symmetry.has_value());
  EXPECT_EQ(plain.samples.size(), 300u);
  EXPECT_EQ(plain.symmetry_order, 1u);
  EXPECT_EQ(plain.symmetry_description, "none (not detected)");
}

TEST(PartModelInfo, CarriesTheDiscreteGroup) {
  const PartModelInfo& bar = info("clamp", "clamp_bar");
  ASSERT_EQ(bar.discrete_symmetries.size(), 4u);
  EXPECT_EQ(bar.symmetry_order, 4u);
  EXPECT_EQ(bar.symmetry_description, "D2 (C2 about x, y, z)");
  EXPECT_TRUE(bar.discrete_symmetries.front().isIdentity(1e-12));
  const PartModelInfo& handle = info("screwdriver", "screwdriver_handle");
  EXPECT_EQ(handle.symmetry_order, 1u);
  EXPECT_EQ(handle.symmetry_description, "continuous about x");
  const PartModelInfo& jaw = info("clamp", "clamp_top_clamp");
  EXPECT_EQ(jaw.symmetry_order, 1u);
  EXPECT_EQ(jaw.symmetry_description, "none");
}

TEST(PartErrors, HalfTurnsOfTheBarAreFree) {
  const PartModelInfo& bar = info("clamp", "clamp_bar");
  for (int k = 0; k < 3; ++k) {
    const Eigen::Isometry3d flip = test::rotation_about(Eigen::Vector3d::Unit(k), bar.centre, kPi);
    PartErrors e = part_errors(bar, kTruth * flip, kTruth);
    EXPECT_NEAR(e.rot_err_deg, 180, 1e-6) << k;  // the raw error stays
    EXPECT_NEAR(e.rot_err_sym_deg, 0, 1e-6) << k;
    EXPECT_NEAR(e.trans_err_cm, 0, 1e-9) << k;   // the turns are about the centre
    EXPECT_LT(e.add_s_cm, 1e-4) << k;
    EXPECT_GT(e.add_cm, 0.5) << k;
    // A flip and a small error on top: the small error is what remains.
    const Eigen::Isometry3d small = test::rotation_about(Eigen::Vector3d(1, 2, 3), bar.centre, 3 * kPi / 180);
    e = part_errors(bar, kTruth * flip * small, kTruth);
    EXPECT_NEAR(e.rot_err_sym_deg, 3, 1e-6) << k;
    EXPECT_GT(e.rot_err_deg, 170) << k;
  }
  // Any rotation: the symmetric error is the brute-force minimum over the group and never above the raw one.
  for (int i = 0; i < 20; ++i) {
    const Eigen::Matrix3d r = test::pose(0.7 * i, 1.3 * i + 0.2, 2.1 * i - 0.4, Eigen::Vector3d::Zero()).linear();
    const PartErrors e = part_errors(bar, kTruth * Eigen::Isometry3d(r), kTruth);
    double best = 360;
    for (const Eigen::Matrix3d& s : bar.discrete_symmetries)
      best = std::min(best, rotation_error_deg(kTruth.linear() * r, kTruth.linear() * s));
    EXPECT_NEAR(e.rot_err_sym_deg, best, 1e-9);
    EXPECT_LE(e.rot_err_sym_deg, e.rot_err_deg + 1e-12);
    // D2 in quaternions is {±1, ±i, ±j, ±k}: the error is 2 acos(max |q_k|) <= 2 acos(1/2) = 120°.
    EXPECT_LE(e.rot_err_sym_deg, 120 + 1e-9);
  }
}

TEST(PartErrors, CylinderEndOverEnd) {
  // A plain cylinder: continuous about z and a half turn about x.
  const PartModelInfo c = make_part_model_info("cylinder", model::make_cylinder(0.02, 0.1, 32));
  ASSERT_TRUE(c.symmetry.has_value());
  EXPECT_EQ(c.symmetry_order, 2u);
  EXPECT_EQ(c.symmetry_description, "continuous about z, C2 about x");
  for (double deg : {180.0, 170.0, 30.0}) {
    const PartErrors e = part_errors(c, kTruth * test::rotation_about(Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero(), deg * kPi / 180), kTruth);
    EXPECT_NEAR(e.rot_err_deg, deg, 1e-6);
    EXPECT_NEAR(e.rot_err_sym_deg, std::min(deg, 180 - deg), 1e-6);
  }
  // The screwdriver's handle, a body of revolution with different ends, keeps the full error.
  const PartModelInfo& h = info("screwdriver", "screwdriver_handle");
  const PartErrors e = part_errors(h, kTruth * test::rotation_about(Eigen::Vector3d::UnitY(), h.centre, kPi), kTruth);
  EXPECT_NEAR(e.rot_err_sym_deg, 180, 1e-6);
}

TEST(PartErrors, ZeroForTheTruth) {
  for (const auto& [tool, part] : {std::pair{"clamp", "clamp_handle"}, std::pair{"screwdriver", "screwdriver_tip"}}) {
    const PartErrors e = part_errors(info(tool, part), kTruth, kTruth);
    EXPECT_NEAR(e.trans_err_cm, 0, 1e-9);
    EXPECT_NEAR(e.rot_err_deg, 0, 1e-9);
    EXPECT_NEAR(e.rot_err_sym_deg, 0, 1e-9);
    EXPECT_NEAR(e.add_cm, 0, 1e-9);
    EXPECT_NEAR(e.add_s_cm, 0, 1e-6);
  }
}

TEST(PartErrors, PureTranslation) {
  const PartModelInfo& i = info("grey_pliers", "grey_pliers_handle_left");
  // 3 cm, 4 cm in the camera frame: 5 cm, whatever the part.
  Eigen::Isometry3d est = kTruth;
  est.translation() += Eigen::Vector3d(0.03, 0.04, 0);
  PartErrors e = part_errors(i, est, kTruth);
  EXPECT_NEAR(e.trans_err_cm, 5, 1e-9);
  EXPECT_NEAR(e.add_cm, 5, 1e-9);
  EXPECT_NEAR(e.rot_err_deg, 0, 1e-9);
  EXPECT_LE(e.add_s_cm, e.add_cm + 1e-9);  // ADD-S never exceeds ADD

  // 50 cm along the part's z, its 13.8 mm thickness: every moved point is above the whole part,
  // so ADD-S is the offset less at most the thickness.
  est = kTruth * Eigen::Translation3d(0, 0, 0.5);
  e = part_errors(i, est, kTruth);
  EXPECT_NEAR(e.trans_err_cm, 50, 1e-9);
  EXPECT_NEAR(e.add_cm, 50, 1e-9);
  EXPECT_LE(e.add_s_cm, 50 + 1e-9);
  EXPECT_GE(e.add_s_cm, 50 - 1.38);
  // And 2 m: the relative difference shrinks with the offset.
  e = part_errors(i, kTruth * Eigen::Translation3d(0, 0, 2.0), kTruth);
  EXPECT_NEAR(e.add_s_cm, 200, 1.38);
}

TEST(PartErrors, RotationAboutTheSymmetryAxisIsFree) {
  const PartModelInfo& i = info("screwdriver", "screwdriver_handle");
  const SymmetryAxis& a = *i.symmetry;
  for (double deg : {10.0, 70.0, 180.0}) {
    const Eigen::Isometry3d est = kTruth * test::rotation_about(a.direction, a.point, deg * kPi / 180);
    const PartErrors e = part_errors(i, est, kTruth);
    EXPECT_NEAR(e.rot_err_deg, deg, 1e-6);
    EXPECT_NEAR(e.rot_err_sym_deg, 0, 1e-6);
    EXPECT_NEAR(e.trans_err_cm, 0, 1e-6);  // the centre is on the axis
    EXPECT_LT(e.add_s_cm, 0.08);           // the flutes: under a millimetre
    EXPECT_GT(e.add_cm, deg > 50 ? 1.0 : 0.1);
  }
  // A faceted cylinder made here: ADD-S is the facets' few micrometres.
  const PartModelInfo c = make_part_model_info("cylinder", model::make_cylinder(0.02, 0.1, 32));
  ASSERT_TRUE(c.symmetry.has_value());
  const PartErrors e = part_errors(c, kTruth * test::rotation_about(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), 0.3), kTruth);
  EXPECT_LT(e.add_s_cm, 0.005);
  EXPECT_NEAR(e.rot_err_sym_deg, 0, 1e-9);
  EXPECT_NEAR(e.rot_err_deg, 0.3 * 180 / kPi, 1e-9);
}

TEST(PartErrors, RotationAboutAnotherAxis) {
  const PartModelInfo& i = info("flashlight", "flashlight_base");
  // 30 degrees about the part's z through the centre: perpendicular to the axis x, so the
  // symmetric error is the whole angle.
  Eigen::Isometry3d est = kTruth * test::rotation_about(Eigen::Vector3d::UnitZ(), i.centre, 30 * kPi / 180);
  PartErrors e = part_errors(i, est, kTruth);
  EXPECT_NEAR(e.rot_err_deg, 30, 1e-9);
  EXPECT_NEAR(e.rot_err_sym_deg, 30, 1e-6);
  EXPECT_NEAR(e.trans_err_cm, 0, 1e-9);
  EXPECT_GT(e.add_s_cm, 0.5);

  // About an axis 45 degrees from x: the symmetric error is the minimum over turns about x,
  // here found by brute force.
  const Eigen::Vector3d tilted = Eigen::Vector3d(1, 1, 0).normalized();
  est = kTruth * test::rotation_about(tilted, i.centre, 50 * kPi / 180);
  e = part_errors(i, est, kTruth);
  EXPECT_NEAR(e.rot_err_deg, 50, 1e-9);
  double best = 360;
  for (int k = 0; k < 36000; ++k) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(2 * kPi * k / 36000, Eigen::Vector3d::UnitX()).toRotationMatrix();
    best = std::min(best, rotation_error_deg(est.linear() * turn, kTruth.linear()));
  }
  EXPECT_NEAR(e.rot_err_sym_deg, best, 0.01);
  EXPECT_LT(e.rot_err_sym_deg, 50);

  // Without a symmetry axis the symmetric error is the plain one.
  const PartModelInfo& bar = info("clamp", "clamp_bar");
  e = part_errors(bar, kTruth * test::rotation_about(Eigen::Vector3d::UnitX(), bar.centre, 0.5), kTruth);
  EXPECT_NEAR(e.rot_err_deg, 0.5 * 180 / kPi, 1e-9);
  EXPECT_EQ(e.rot_err_sym_deg, e.rot_err_deg);
  EXPECT_GT(e.add_s_cm, 0.1);
}

TEST(PartErrors, BoxMadeHere) {
  const PartModelInfo b = make_part_model_info("box", model::make_box({0.1, 0.04, 0.02}));
  EXPECT_FALSE(b.symmetry.has_value());
  EXPECT_EQ(b.symmetry_order, 4u);
  EXPECT_LT(b.centre.norm(), 1e-9);
  // Half a turn about x maps the box onto itself: ADD-S ~0, the rotation error 180, the
  // symmetric one 0.
  PartErrors e = part_errors(b, kTruth * test::rotation_about(Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(), kPi), kTruth);
  EXPECT_NEAR(e.rot_err_deg, 180, 1e-6);
  EXPECT_NEAR(e.rot_err_sym_deg, 0, 1e-6);
  EXPECT_LT(e.add_s_cm, 1e-6);
  // A quarter turn does not.
  e = part_errors(b, kTruth * test::rotation_about(Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(), kPi / 2), kTruth);
  EXPECT_NEAR(e.rot_err_deg, 90, 1e-6);
  EXPECT_NEAR(e.rot_err_sym_deg, 90, 1e-6);
  EXPECT_GT(e.add_s_cm, 0.3);
}

TEST(PartErrors, SmallAnglesAreAccurate) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1e-7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(rotation_error_deg(r, Eigen::Matrix3d::Identity()), 1e-7 * 180 / kPi, 1e-15);
  EXPECT_NEAR(axis_rotation_error_deg(r, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3).normalized()), 0, 1e-12);
}

TEST(PartErrors, BadPosesThrowNamingThePart) {
  const PartModelInfo& i = info("screwdriver", "screwdriver_tip");
  Eigen::Isometry3d nan = kTruth;
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const auto message = [&](const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
    try {
      part_errors(i, est, truth);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  std::string m = message(nan, kTruth);
  EXPECT_NE(m.find("screwdriver_tip"), std::string::npos) << m;
  EXPECT_NE(m.find("estimated"), std::string::npos) << m;
  EXPECT_NE(m.find("non-finite"), std::string::npos) << m;
  Eigen::Isometry3d inf = kTruth;
  inf.linear()(1, 2) = std::numeric_limits<double>::infinity();
  m = message(kTruth, inf);
  EXPECT_NE(m.find("true pose"), std::string::npos) << m;
  Eigen::Isometry3d scaled = kTruth;
  scaled.linear() *= 1.01;
  m = message(scaled, kTruth);
  EXPECT_NE(m.find("not a rigid transform"), std::string::npos) << m;
  EXPECT_THROW(part_errors(PartModelInfo{}, kTruth, kTruth), std::invalid_argument);
}

TEST(PartModelInfo, EmptyMeshThrowsNamingThePart) {
  try {
    make_part_model_info("ghost_link", model::Mesh{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ghost_link"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcpl::metrics
