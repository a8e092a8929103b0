// Forward kinematics against transforms worked out by hand from the URDF's numbers.
#include <cmath>
#include <numbers>

#include "test_util.hpp"

namespace mcpl::model::test {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d rows(double a, double b, double c, double d, double e, double f, double g, double h, double i) {
  Eigen::Matrix3d m;
  m << a, b, c, d, e, f, g, h, i;
  return m;
}

// base -shoulder (revolute about z, at (0,0,0.1), [-pi/2, pi/2])-> upper
//      -elbow (revolute about y, at (0.2,0,0) of upper, [0, pi/2])-> fore
std::string arm() {
  return robot(box_link("base") + box_link("upper") + box_link("fore") +
               joint("shoulder", "revolute", "base", "upper",
                     "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>"
                     "<limit lower=\"-1.5707963267948966\" upper=\"1.5707963267948966\" effort=\"1\" velocity=\"1\"/>") +
               joint("elbow", "revolute", "upper", "fore",
                     "<origin xyz=\"0.2 0 0\"/><axis xyz=\"0 1 0\"/>"
                     "<limit lower=\"0\" upper=\"1.5707963267948966\" effort=\"1\" velocity=\"1\"/>"));
}

TEST(Kinematics, ArmAtItsUpperLimits) {
  const auto m = parse(arm());
  const auto p = m.forward_kinematics({{"shoulder", kPi / 2}, {"elbow", kPi / 2}});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(near_pose(p[0], Eigen::Matrix3d::Identity(), {0, 0, 0}));
  // upper = T(0,0,0.1) Rz(90)
  EXPECT_TRUE(near_pose(p[1], rows(0, -1, 0, 1, 0, 0, 0, 0, 1), {0, 0, 0.1}));
  // fore = upper T(0.2,0,0) Ry(90): origin (0,0,0.1) + Rz(90)(0.2,0,0) = (0,0.2,0.1);
  // Rz(90) Ry(90) = [0 -1 0; 0 0 1; -1 0 0] (its x axis points down).
  EXPECT_TRUE(near_pose(p[2], rows(0, -1, 0, 0, 0, 1, -1, 0, 0), {0, 0.2, 0.1}));
  // The forearm's point (0.3,0,0) hangs 0.3 below the elbow.
  EXPECT_TRUE((p[2] * Eigen::Vector3d(0.3, 0, 0)).isApprox(Eigen::Vector3d(0, 0.2, -0.2)));
}

TEST(Kinematics, ArmAtItsLowerLimits) {
  const auto m = parse(arm());
  const auto p = m.forward_kinematics({{"shoulder", -kPi / 2}, {"elbow", 0.0}});
  EXPECT_TRUE(near_pose(p[1], rows(0, 1, 0, -1, 0, 0, 0, 0, 1), {0, 0, 0.1}));
  EXPECT_TRUE(near_pose(p[2], rows(0, 1, 0, -1, 0, 0, 0, 0, 1), {0, -0.2, 0.1}));
}

TEST(Kinematics, LimitPosesAreTheRelativePosesAtTheLimits) {
  const auto m = parse(arm());
  const Edge& elbow = m.edge("elbow");
  const auto [lo, hi] = elbow.limit_poses();
  EXPECT_TRUE(near_pose(lo, Eigen::Matrix3d::Identity(), {0.2, 0, 0}));
  EXPECT_TRUE(near_pose(hi, rows(0, 0, 1, 0, 1, 0, -1, 0, 0), {0.2, 0, 0}));  // Ry(90)
  // The relative pose of the child given the parent is what FK composes.
  const auto p = m.forward_kinematics({{"shoulder", 0.3}, {"elbow", 0.4}});
  EXPECT_TRUE((p[1].inverse() * p[2]).isApprox(elbow.relative_pose(0.4), 1e-12));
}

TEST(Kinematics, OriginRotationComposesBeforeTheJointMotion) {
  // origin rpy (0,0,90deg) at (1,0,0), axis x: child = T(1,0,0) Rz(90) Rx(q).
  const auto m = parse(robot(box_link("a") + box_link("b") +
                             joint("j", "revolute", "a", "b",
                                   "<origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/><axis xyz=\"1 0 0\"/>"
                                   "<limit lower=\"0\" upper=\"1.5707963267948966\" effort=\"1\" velocity=\"1\"/>")));
  const auto p = m.forward_kinematics({{"j", kPi / 2}});
  // Rz(90) Rx(90) = [0 0 1; 1 0 0; 0 1 0]
  EXPECT_TRUE(near_pose(p[1], rows(0, 0, 1, 1, 0, 0, 0, 1, 0), {1, 0, 0}));
  // The axis, in the child frame, is x; so is the rotated child's x axis in the parent: Rz(90)x = y.
  EXPECT_TRUE(m.edge("j").axis.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((p[1].linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(Kinematics, PrismaticJointSlidesAlongItsAxisWithinItsLimits) {
  // The bar clamp's sliding jaw: origin (0.05,0,0), axis x, [0.06, 0.20].
  const auto m = parse(robot(box_link("bar") + box_link("jaw") +
                             joint("slide", "prismatic", "bar", "jaw",
                                   "<origin xyz=\"0.05 0 0\"/><axis xyz=\"1 0 0\"/>"
                                   "<limit lower=\"0.06\" upper=\"0.20\" effort=\"1\" velocity=\"1\"/>")));
  EXPECT_TRUE(near_pose(m.forward_kinematics({{"slide", 0.06}})[1], Eigen::Matrix3d::Identity(), {0.11, 0, 0}));
  EXPECT_TRUE(near_pose(m.forward_kinematics({{"slide", 0.20}})[1], Eigen::Matrix3d::Identity(), {0.25, 0, 0}));
  const auto [lo, hi] = m.edge("slide").limit_poses();
  EXPECT_TRUE(near_pose(lo, Eigen::Matrix3d::Identity(), {0.11, 0, 0}));
  EXPECT_TRUE(near_pose(hi, Eigen::Matrix3d::Identity(), {0.25, 0, 0}));
  // 0 is outside [0.06, 0.20]: a missing value is the midpoint 0.13.
  EXPECT_DOUBLE_EQ(m.edge("slide").default_value(), 0.13);
  EXPECT_DOUBLE_EQ(m.default_configuration().at("slide"), 0.13);
  EXPECT_TRUE(near_pose(m.forward_kinematics()[1], Eigen::Matrix3d::Identity(), {0.18, 0, 0}));
}

TEST(Kinematics, MissingValueIsZeroWhenZeroIsWithinTheLimits) {
  const auto m = parse(arm());
  EXPECT_EQ(m.edge("shoulder").default_value(), 0.0);
  const auto p = m.forward_kinematics();
  EXPECT_TRUE(near_pose(p[2], Eigen::Matrix3d::Identity(), {0.2, 0, 0.1}));
}

TEST(Kinematics, FixedLinkAfterTheMovableJointRotatesAboutTheJointNotTheChild) {
  // p -revolute j about z at the origin-> m (no visual) -fixed (0.1,0,0)-> c.
  // At 90 degrees c is at Rz(90)(0.1,0,0) = (0,0.1,0); in c's frame the axis passes (-0.1,0,0).
  const auto m = parse(robot(box_link("p") + bare_link("m") + box_link("c") +
                             joint("j", "revolute", "p", "m",
                                   "<axis xyz=\"0 0 1\"/><limit lower=\"-3.2\" upper=\"3.2\" effort=\"1\" velocity=\"1\"/>") +
                             joint("f", "fixed", "m", "c", "<origin xyz=\"0.1 0 0\"/>")));
  const Edge& e = m.edge("j");
  EXPECT_TRUE(near_pose(e.origin, Eigen::Matrix3d::Identity(), {0.1, 0, 0}));
  EXPECT_TRUE(e.axis.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(e.axis_point.isApprox(Eigen::Vector3d(-0.1, 0, 0)));
  const auto p = m.forward_kinematics({{"j", kPi / 2}});
  EXPECT_TRUE(near_pose(p[1], rows(0, -1, 0, 1, 0, 0, 0, 0, 1), {0, 0.1, 0}));
}

TEST(Kinematics, FixedLinkWithRotationAfterTheJointExpressesTheAxisInTheChildFrame) {
  // p -prismatic s along x-> m -fixed rpy (0,0,90deg)-> c: in c's frame the slide is along -y.
  const auto m = parse(robot(box_link("p") + bare_link("m") + box_link("c") +
                             joint("s", "prismatic", "p", "m",
                                   "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.3\" effort=\"1\" velocity=\"1\"/>") +
                             joint("f", "fixed", "m", "c", "<origin rpy=\"0 0 1.5707963267948966\"/>")));
  EXPECT_TRUE(m.edge("s").axis.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE(near_pose(m.forward_kinematics({{"s", 0.3}})[1], rows(0, -1, 0, 1, 0, 0, 0, 0, 1), {0.3, 0, 0}));
}

TEST(Kinematics, FixedLinkBeforeTheMovableJointComposesFirst) {
  // p -fixed (0,0,0.5) rpy (0,0,90deg)-> m -prismatic along x [0,0.3]-> c: at 0.3, c = (0,0.3,0.5).
  const auto m = parse(robot(box_link("p") + bare_link("m") + box_link("c") +
                             joint("f", "fixed", "p", "m", "<origin xyz=\"0 0 0.5\" rpy=\"0 0 1.5707963267948966\"/>") +
                             joint("s", "prismatic", "m", "c",
                                   "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.3\" effort=\"1\" velocity=\"1\"/>")));
  EXPECT_TRUE(near_pose(m.forward_kinematics({{"s", 0.3}})[1], rows(0, -1, 0, 1, 0, 0, 0, 0, 1), {0, 0.3, 0.5}));
  EXPECT_TRUE(m.edge("s").axis_point.isZero());
}

TEST(Kinematics, ContinuousJointTakesAnyValue) {
  const auto m = parse(robot(box_link("hub") + box_link("wheel") +
                             joint("spin", "continuous", "hub", "wheel", "<axis xyz=\"0 0 1\"/>")));
  const auto p = m.forward_kinematics({{"spin", 3 * kPi}});  // = Rz(pi)
  EXPECT_TRUE(near_pose(p[1], rows(-1, 0, 0, 0, -1, 0, 0, 0, 1), {0, 0, 0}));
}

TEST(Kinematics, ValuesOutsideTheLimitsAreAnErrorOrClamped) {
  const auto m = parse(arm());
  try {
    (void)m.forward_kinematics({{"elbow", 2.0}});
    FAIL() << "no error";
  } catch (const ModelError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("inline_test.urdf"), std::string::npos) << w;
    EXPECT_NE(w.find("joint 'elbow'"), std::string::npos) << w;
    EXPECT_NE(w.find("outside the limits [0, 1.5707963267948966]"), std::string::npos) << w;
  }
  FkOptions clamp;
  clamp.clamp = true;
  const auto p = m.forward_kinematics({{"elbow", 2.0}}, clamp);
  EXPECT_TRUE(near_pose(p[2], rows(0, 0, 1, 0, 1, 0, -1, 0, 0), {0.2, 0, 0.1}));  // Ry(90)
  // Within the rounding tolerance a value just past the limit is the limit.
  EXPECT_NO_THROW((void)m.forward_kinematics({{"elbow", kPi / 2 + 1e-12}}));
}

TEST(Kinematics, UnknownFixedAndNonFiniteValuesAreErrorsNamingTheJoint) {
  const auto m = parse(robot(box_link("a") + box_link("b") + box_link("c") +
                             joint("j", "revolute", "a", "b", "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") +
                             joint("weld", "fixed", "a", "c")));
  auto message = [&](const JointConfiguration& q) {
    try {
      (void)m.forward_kinematics(q);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown = message({{"nope", 0.0}});
  EXPECT_NE(unknown.find("joint 'nope'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("movable joints: j"), std::string::npos) << unknown;
  EXPECT_NE(message({{"weld", 0.0}}).find("joint 'weld': is a fixed joint"), std::string::npos);
  const std::string nan = message({{"j", std::nan("")}});
  EXPECT_NE(nan.find("joint 'j': value nan is not finite"), std::string::npos) << nan;
  FkOptions lenient;
  lenient.allow_unknown_joints = true;
  EXPECT_NO_THROW((void)m.forward_kinematics({{"nope", 1.0}}, lenient));
}

TEST(Kinematics, MimicJointFollowsItsLeaderWhenNotGiven) {
  // Two gripper fingers: right = -1 * left + 0.01.
  const auto m = parse(robot(box_link("palm") + box_link("left") + box_link("right") +
                             joint("left_j", "prismatic", "palm", "left",
                                   "<axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"0.04\" effort=\"1\" velocity=\"1\"/>") +
                             joint("right_j", "prismatic", "palm", "right",
                                   "<axis xyz=\"0 1 0\"/><limit lower=\"-0.04\" upper=\"0.01\" effort=\"1\" velocity=\"1\"/>"
                                   "<mimic joint=\"left_j\" multiplier=\"-1\" offset=\"0.01\"/>")));
  ASSERT_TRUE(m.edge("right_j").mimic.has_value());
  EXPECT_EQ(m.edge("right_j").mimic->joint, "left_j");
  const auto p = m.forward_kinematics({{"left_j", 0.03}});
  EXPECT_NEAR(p[1].translation().y(), 0.03, 1e-12);
  EXPECT_NEAR(p[2].translation().y(), -0.02, 1e-12);
  // Given explicitly, the value is the configuration's.
  EXPECT_NEAR(m.forward_kinematics({{"left_j", 0.03}, {"right_j", 0.0}})[2].translation().y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace mcpl::model::test
