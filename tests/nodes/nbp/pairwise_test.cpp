// The pairwise potential: 1 inside the joint's range, exp(-beta * distance) outside it, for the
// tools' real joints and for poses off the joint's motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ap_fixed.h"
#include "mcpl/geometry/eigen.hpp"
#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/joint_model.hpp"
#include "mcpl/nbp/neighbour.hpp"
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

// The potential as first written: the joint value by atan2 (or the projection on the axis),
// clamped, the joint's pose there, and the distance of the relative pose to it. The kernel
// works the same distance out without the angle (joint_potential); both must agree.
double reference_potential(const JointModel<double>& j, const DualQuat<double>& parent, const DualQuat<double>& child) {
  const DualQuat<double> rel = geometry::inverse(parent) * child;
  double q = joint_value_of(j, rel);
  if (j.kind != JointKind::continuous) q = std::clamp(q, j.lower, j.upper);
  return std::exp(-kBeta * geometry::distance(rel, joint_pose(j, q), kWeight));
}

TEST(Pairwise, AgreesWithTheJointValueFormulationOnEveryKindOfJoint) {
  Rng rng(7);
  std::vector<JointModel<double>> joints;
  for (const char* tool : {"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"})
  {
    const auto m = load(tool);
    for (const auto& e : m.edges()) joints.push_back(joint_model(e));
  }
  // Beyond the tools: limits past a half turn, a continuous joint, an offset axis, a fixed joint.
  JointModel<double> wide;
  wide.kind = JointKind::revolute;
  wide.origin = geometry::random_pose<double>(rng, {-0.05, -0.05, -0.05}, {0.05, 0.05, 0.05});
  wide.axis = geometry::normalise(Vec3<double>{0.3, -0.5, 0.8});
  wide.axis_point = {0.02, -0.01, 0.03};
  wide.lower = -4.0;
  wide.upper = 1.0;
  joints.push_back(wide);
  JointModel<double> continuous = wide;
  continuous.kind = JointKind::continuous;
  joints.push_back(continuous);
  JointModel<double> fixed = wide;
  fixed.kind = JointKind::fixed;
  joints.push_back(fixed);
  int compared = 0, clamped = 0;
  for (const JointModel<double>& j : joints) {
    for (int k = 0; k < 400; ++k) {
      const auto parent = geometry::random_pose<double>(rng, {-0.3, -0.3, 0.5}, {0.3, 0.3, 1.0});
      DualQuat<double> child;
      if (k % 2 == 0) {  // on the joint's motion, anywhere from beyond the lower limit to beyond the upper
        const double q = j.lower - 1.0 + (j.upper - j.lower + 2.0) * rng.uniform();
        child = parent * joint_pose(j, q);
        clamped += q < j.lower || q > j.upper;
      } else {  // near it: a small random motion off the manifold
        const DualQuat<double> off = geometry::from_rotation_translation(geometry::random_rotation<double>(rng, 0.3),
                                                                         geometry::random_gaussian_vector<double>(rng, 0.01));
        child = parent * joint_pose(j, j.lower + (j.upper - j.lower) * rng.uniform()) * off;
      }
      const double want = reference_potential(j, parent, child);
      const double got = pairwise_potential(j, parent, child, kWeight, kBeta);
      EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, want)) << "kind " << static_cast<int>(j.kind) << " pair " << k;
      ++compared;
    }
  }
  EXPECT_GT(clamped, 500);  // the limits were exercised
  EXPECT_EQ(compared, static_cast<int>(joints.size()) * 400);
  // A rotation by a half turn about an axis perpendicular to a revolute joint's: no twist can be
  // read (q = 0), and q = 0 lies outside [0.2, 0.5], so the potential measures to the lower limit.
  JointModel<double> offset = wide;
  offset.axis = {0, 0, 1};
  offset.origin = DualQuat<double>::identity();
  offset.lower = 0.2;
  offset.upper = 0.5;
  const DualQuat<double> flip = geometry::from_rotation(Quat<double>{0, 1, 0, 0});
  EXPECT_NEAR(pairwise_potential(offset, DualQuat<double>::identity(), flip, kWeight, kBeta),
              reference_potential(offset, DualQuat<double>::identity(), flip), 1e-12);
}

TEST(Pairwise, TheCoreGivesThePotentialsBitsForEveryPair) {
  Rng rng(8);
  const auto m = load("grey_pliers");
  constexpr int kM = 64;
  for (const auto& e : m.edges()) {
    const JointModel<double> j = joint_model(e);
    DualQuat<double> others[kM];
    double w[kM], terms[kM];
    for (int k = 0; k < kM; ++k) {
      others[k] = geometry::random_pose<double>(rng, {-0.3, -0.3, 0.5}, {0.3, 0.3, 1.0});
      w[k] = rng.uniform();
    }
    const DualQuat<double> x_s = others[0] * joint_pose(j, e.lower);
    for (const bool s_is_parent : {true, false}) {
      pairwise_core<kM>(j, s_is_parent, x_s, others, w, partition(kM, 0, 1), kWeight, kBeta, terms);
      for (int k = 0; k < kM; ++k) {
        const double psi = s_is_parent ? pairwise_potential(j, x_s, others[k], kWeight, kBeta) : pairwise_potential(j, others[k], x_s, kWeight, kBeta);
        EXPECT_EQ(terms[k], w[k] * psi) << e.name << " " << k;
      }
    }
  }
}

// In the paper's pose format (16 bits, 4 of them integer: nothing beyond +-8) the potential
// follows double's as closely as the joint-value formulation does in that format, also where the
// twist about the axis is nearly undefined (a half turn about an axis across the joint's), where
// 1 / n would overflow the format.
TEST(Pairwise, FollowsDoubleInThePapersFixedPointPoseFormat) {
  typedef ap_fixed<16, 4> P;
  const auto to_p = [](const DualQuat<double>& q) { return geometry::cast<P>(q); };
  Rng rng(9);
  const auto m = load("grey_pliers");
  double worst = 0, worst_old = 0, sum = 0, sum_old = 0;
  int n = 0;
  for (const auto& e : m.edges()) {
    const JointModel<double> jd = joint_model(e);
    const JointModel<P> jp = cast<P>(jd);
    for (int k = 0; k < 200; ++k) {
      const Pair p = place(e, e.lower + (e.upper - e.lower) * rng.uniform(), rng);
      const DualQuat<double> off = geometry::from_rotation_translation(geometry::random_rotation<double>(rng, 0.05),
                                                                       geometry::random_gaussian_vector<double>(rng, 0.003));
      const DualQuat<double> child = p.child * off;
      const double want = pairwise_potential(jd, p.parent, child, kWeight, kBeta);
      const float got = pairwise_potential<float, P>(jp, to_p(p.parent), to_p(child), P(kWeight), static_cast<float>(kBeta));
      worst = std::max(worst, std::abs(static_cast<double>(got) - want));
      sum += std::abs(static_cast<double>(got) - want);
      {
        const DualQuat<P> rel = geometry::inverse(to_p(p.parent)) * to_p(child);
        P q = joint_value_of(jp, rel);
        if (q < jp.lower) q = jp.lower;
        if (q > jp.upper) q = jp.upper;
        const P d = geometry::distance(rel, joint_pose(jp, q), P(kWeight));
        const float old = numeric::exp(-(static_cast<float>(kBeta) * numeric::convert<float>(d)));
        worst_old = std::max(worst_old, std::abs(static_cast<double>(old) - want));
        sum_old += std::abs(static_cast<double>(old) - want);
        ++n;
      }
    }
  }
  // A 16-bit pose is coarse against beta = 50 / m (psi moves by a quarter on average for either
  // formulation); the rewrite must be no coarser than the joint-value formulation in that format.
  EXPECT_LT(sum / n, 1.1 * sum_old / n + 0.005) << "mean error " << sum / n << " against " << sum_old / n;
  EXPECT_LT(worst, worst_old + 0.02) << "worst error " << worst << " against " << worst_old;
  JointModel<double> hinge;
  hinge.kind = JointKind::revolute;
  hinge.axis = {0, 0, 1};
  hinge.lower = -1;
  hinge.upper = 1;
  // Almost a half turn about x: w and the component along z both small; 181 / 4096 makes n within
  // a hair of 1/16, where 1 / n = 16 would wrap to about 0 in the format.
  for (const double c : {0.004, 0.01, 0.03, 181.0 / 4096}) {
    const Quat<double> r{c, std::sqrt(1 - 2 * c * c), 0, c};
    const DualQuat<double> child = geometry::from_rotation(r);
    const double want = pairwise_potential(hinge, DualQuat<double>::identity(), child, kWeight, kBeta);
    const float got = pairwise_potential<float, P>(cast<P>(hinge), to_p(DualQuat<double>::identity()), to_p(child), P(kWeight), static_cast<float>(kBeta));
    EXPECT_LT(want, 1e-6) << c;
    EXPECT_LT(got, 1e-3f) << c;
  }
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
