// The pairwise potential: 1 inside the joint's range, exp(-beta * distance) outside it, for the
// tools' real joints and for poses off the joint's motion.
#include <gtest/gtest.h>

#include <cmath>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/joint_model.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::nbp {
namespace {

model::ArticulatedModel load(const std::string& tool) {
  return model::load_urdf(std::string(MCPL_SOURCE_DIR) + "/data/objects/" + tool + "/" + tool + ".urdf", [] {
    model::LoadOptions o;
    o.load_meshes = false;
    return o;
  }());
}

// A parent pose somewhere in front of the camera; the child placed by the model's own FK.
struct Pair {
  DualQuat<double> parent, child;
};
Pair place(const model::Edge& e, double q, Rng& rng) {
  const auto parent = geometry::random_pose<double>(rng, {-0.3, -0.3, 0.5}, {0.3, 0.3, 1.0});
  const Eigen::Isometry3d child = geometry::to_isometry(parent) * e.relative_pose(q);
  return {parent, geometry::dual_quat_from_isometry(child)};
}

constexpr double kWeight = 0.1, kBeta = 50.0;

TEST(Pairwise, IsOneAnywhereInsideTheRangeOfEveryToolJoint) {
  Rng rng(1);
  for (const char* tool : {"clamp", "grey_pliers", "longnose_pliers", "screwdriver"}) {
    const auto m = load(tool);
    for (const auto& e : m.edges()) {
      const JointModel<double> j = joint_model(e);
      for (int k = 0; k <= 10; ++k) {
        const double q = e.lower + (e.upper - e.lower) * k / 10.0;
        const Pair p = place(e, q, rng);
        EXPECT_NEAR(joint_value_of(j, geometry::inverse(p.parent) * p.child), q, 1e-9) << tool << " " << e.name;
        EXPECT_NEAR(pairwise_potential(j, p.parent, p.child, kWeight, kBeta), 1.0, 1e-7) << tool << " " << e.name << " q " << q;
      }
    }
  }
}

TEST(Pairwise, FallsExponentiallyWithTheDistanceBeyondALimit) {
  Rng rng(2);
  // The clamp's jaw slides: beyond the upper limit by d the distance is d metres.
  const auto clamp = load("clamp");
  const auto& slide = clamp.edge("clamp_slide");
  const JointModel<double> js = joint_model(slide);
  for (double d : {0.001, 0.01, 0.05}) {
    const Pair p = place(slide, slide.upper + d, rng);
    EXPECT_NEAR(pairwise_potential(js, p.parent, p.child, kWeight, kBeta), std::exp(-kBeta * d), 1e-6) << d;
    const Pair below = place(slide, slide.lower - d, rng);
    EXPECT_NEAR(pairwise_potential(js, below.parent, below.child, kWeight, kBeta), std::exp(-kBeta * d), 1e-6) << d;
  }
  // The pliers' pivot: beyond the opening limit by a radians the distance is weight * a (the
  // jaw frame sits on the pivot, so it does not move).
  const auto pliers = load("red_pliers");
  const auto& pivot = pliers.edge("red_pliers_pivot");
  const JointModel<double> jp = joint_model(pivot);
  for (double a : {0.02, 0.1, 0.3}) {
    const Pair p = place(pivot, pivot.upper + a, rng);
    EXPECT_NEAR(pairwise_potential(jp, p.parent, p.child, kWeight, kBeta), std::exp(-kBeta * kWeight * a), 1e-6) << a;
  }
}

TEST(Pairwise, PosesTheJointCannotReachAreBelowOne) {
  Rng rng(3);
  const auto pliers = load("grey_pliers");
  const auto& pivot = pliers.edge("grey_pliers_pivot");
  const JointModel<double> j = joint_model(pivot);
  double previous = 1.0;
  for (double sigma : {0.001, 0.005, 0.02}) {
    double mean = 0;
    for (int k = 0; k < 50; ++k) {
      Pair p = place(pivot, 0.25, rng);
      p.child = geometry::perturb(p.child, rng, sigma, sigma * 5);
      mean += pairwise_potential(j, p.parent, p.child, kWeight, kBeta) / 50;
    }
    EXPECT_LT(mean, previous) << sigma;
    EXPECT_LT(mean, 1.0);
    previous = mean;
  }
}

TEST(Pairwise, AFixedJointAcceptsOnlyItsOwnPose) {
  Rng rng(4);
  const auto sd = load("screwdriver");
  const auto& e = sd.edges().at(0);
  ASSERT_FALSE(e.movable());
  const JointModel<double> j = joint_model(e);
  Pair p = place(e, 0.0, rng);
  EXPECT_NEAR(pairwise_potential(j, p.parent, p.child, kWeight, kBeta), 1.0, 1e-9);
  p.child = geometry::from_translation(Vec3<double>{0.01, 0, 0}) * p.child;
  EXPECT_NEAR(pairwise_potential(j, p.parent, p.child, kWeight, kBeta), std::exp(-kBeta * 0.01), 1e-6);
}

TEST(Pairwise, WorksInSinglePrecision) {
  Rng rng(5);
  const auto clamp = load("clamp");
  const auto& slide = clamp.edge("clamp_slide");
  const JointModel<double> jd = joint_model(slide);
  JointModel<float> jf;
  jf.kind = jd.kind;
  jf.origin = geometry::cast<float>(jd.origin);
  jf.axis = {static_cast<float>(jd.axis.x), static_cast<float>(jd.axis.y), static_cast<float>(jd.axis.z)};
  jf.lower = static_cast<float>(jd.lower);
  jf.upper = static_cast<float>(jd.upper);
  const Pair p = place(slide, 0.1, rng);
  EXPECT_NEAR(pairwise_potential<float>(jf, geometry::cast<float>(p.parent), geometry::cast<float>(p.child), 0.1f, 50.0f), 1.0f, 1e-3f);
  const Pair q = place(slide, slide.upper + 0.02, rng);
  EXPECT_NEAR(pairwise_potential<float>(jf, geometry::cast<float>(q.parent), geometry::cast<float>(q.child), 0.1f, 50.0f),
              std::exp(-1.0f), 2e-3f);
}

}  // namespace
}  // namespace mcpl::nbp
