// The samplers: pairwise samples always satisfy the joint, the resampler's counts are the
// systematic ones, the jitter anneals.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/nbp/joint_model.hpp"
#include "mcpl/nbp/schedule.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::nbp {
namespace {

model::ArticulatedModel load(const std::string& tool) {
  model::LoadOptions o;
  o.load_meshes = false;
  return model::load_urdf(std::string(MCPL_SOURCE_DIR) + "/data/objects/" + tool + "/" + tool + ".urdf", o);
}

TEST(PairwiseSampler, EverySampleIsCompatibleInBothDirections) {
  Rng rng(1);
  for (const char* tool : {"clamp", "longnose_pliers"}) {
    const auto m = load(tool);
    for (const auto& e : m.edges()) {
      const JointModel<double> j = joint_model(e);
      std::vector<double> values;
      for (int k = 0; k < 200; ++k) {
        const auto x = geometry::random_pose<double>(rng, {-0.2, -0.2, 0.6}, {0.2, 0.2, 0.9});
        const auto child = pairwise_sample(j, x, true, rng);
        EXPECT_NEAR(pairwise_potential(j, x, child, 0.1, 50.0), 1.0, 1e-7);
        const auto parent = pairwise_sample(j, x, false, rng);
        EXPECT_NEAR(pairwise_potential(j, parent, x, 0.1, 50.0), 1.0, 1e-7);
        values.push_back(joint_value_of(j, geometry::inverse(x) * child));
      }
      if (e.movable()) {  // the joint values cover the range
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        EXPECT_LT(*lo, e.lower + 0.05 * (e.upper - e.lower)) << e.name;
        EXPECT_GT(*hi, e.upper - 0.05 * (e.upper - e.lower)) << e.name;
      }
    }
  }
}

TEST(Resampler, CountsAreTheFloorOrCeilOfTheExpectedOnes) {
  Rng rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> w(37);
    double total = 0;
    for (auto& x : w) total += (x = rng.uniform() * rng.uniform());
    std::vector<int> out(256);
    ASSERT_TRUE((resample_systematic<37, 256>(w.data(), 37, out.data(), 256, rng)));
    EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
    std::map<int, int> count;
    for (auto i : out) ++count[i];
    for (int i = 0; i < 37; ++i) {
      const double expect = 256 * w[static_cast<std::size_t>(i)] / total;
      EXPECT_GE(count[i], std::floor(expect) - 1e-9) << i;
      EXPECT_LE(count[i], std::ceil(expect) + 1e-9) << i;
    }
  }
}

TEST(Resampler, UniformWeightsKeepEveryParticleOnceAndBadWeightsAreRefused) {
  Rng rng(3);
  std::vector<double> w(64, 0.5);
  std::vector<int> out(64);
  ASSERT_TRUE((resample_systematic<64, 64>(w.data(), 64, out.data(), 64, rng)));
  for (int i = 0; i < 64; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], i);
  int keep[4] = {99, 99, 99, 99};
  const double zeros[3] = {0, 0, 0}, nan[3] = {1, std::nan(""), 1}, negative[2] = {1, -1};
  EXPECT_FALSE((resample_systematic<3, 4>(zeros, 3, keep, 4, rng)));
  EXPECT_FALSE((resample_systematic<3, 4>(nan, 3, keep, 4, rng)));
  EXPECT_FALSE((resample_systematic<3, 4>(negative, 2, keep, 4, rng)));
  EXPECT_FALSE((resample_systematic<3, 4>(zeros, 0, keep, 4, rng)));
  EXPECT_EQ(keep[0], 99);
}

TEST(Jitter, AnnealsToItsFloor) {
  JitterSchedule s;
  EXPECT_DOUBLE_EQ(s.translation(0), 0.02);
  EXPECT_LT(s.translation(10), s.translation(5));
  EXPECT_DOUBLE_EQ(s.translation(1000), s.translation_floor);
  EXPECT_DOUBLE_EQ(s.rotation(1000), s.rotation_floor);
  Rng rng(4);
  const auto x = DualQuat<double>::identity();
  double early = 0, late = 0;
  for (int k = 0; k < 500; ++k) {
    early += geometry::norm(geometry::translation(jitter(x, rng, s, 0)));
    late += geometry::norm(geometry::translation(jitter(x, rng, s, 200)));
  }
  EXPECT_GT(early, 5 * late);
}

}  // namespace
}  // namespace mcpl::nbp
