// The belief update: the unary selects particles, every neighbour's message has the same say,
// and a belief with no usable weight is reported, not invented.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "mcpl/nbp/belief.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::nbp {
namespace {

DualQuat<double> at_x(double x) { return geometry::from_translation(Vec3<double>{x, 0, 0}); }

TEST(BeliefUpdate, TheUnaryPicksTheParticlesAndMessagesAreNormalisedApart) {
  Rng rng(1);
  // The node's message memory, two messages of 100 slots one after the other.
  // Message a: particles at x = 0..99, flat weights, a unary that likes x = 3 only.
  // Message b: particles at x = 100..199, weights 1000 times larger, a unary that likes 105.
  const int m = 100;
  std::vector<DualQuat<double>> particles;
  std::vector<double> weights, unary(2 * m, 1e-6);
  for (int i = 0; i < 2 * m; ++i) {
    particles.push_back(at_x(i));
    weights.push_back(i < m ? 1.0 : 1000.0);
  }
  unary[3] = 1.0;
  unary[105] = 1.0;
  std::vector<double> combined(2 * m);
  std::vector<int> picks(m);
  std::vector<DualQuat<double>> out(m);
  ASSERT_TRUE((belief_update<2, m>(2, m, particles.data(), weights.data(), unary.data(), rng, combined.data(), picks.data(), out.data())));
  std::map<int, int> count;
  for (const auto& x : out) ++count[static_cast<int>(std::lround(geometry::translation(x).x))];
  // Half the belief from each message (normalised apart), each at its unary's favourite.
  EXPECT_NEAR(count[3], 50, 1);
  EXPECT_NEAR(count[105], 50, 1);
  // The estimate: the slot of largest combined weight, the first on ties.
  EXPECT_EQ((estimate_slot<2 * m>(combined.data(), 2 * m)), 3);
}

TEST(BeliefUpdate, NoUsableWeightIsReported) {
  Rng rng(2);
  std::vector<DualQuat<double>> p(4, at_x(0));
  std::vector<double> w(4, 1.0), zero(4, 0.0);
  std::vector<double> combined(4);
  std::vector<int> picks(4);
  std::vector<DualQuat<double>> out(4, at_x(7));
  EXPECT_FALSE((belief_update<1, 4>(1, 4, p.data(), w.data(), zero.data(), rng, combined.data(), picks.data(), out.data())));
  EXPECT_EQ(geometry::translation(out[0]).x, 7.0);  // untouched
}

TEST(MessageMemory, NormalisesAndFallsBackToUniform) {
  double w[4] = {1.0, -2.0, 3.0, std::nan("")};
  normalise_weights<4>(w, 4);
  EXPECT_DOUBLE_EQ(w[0], 0.25);
  EXPECT_EQ(w[1], 0.0);
  EXPECT_DOUBLE_EQ(w[2], 0.75);
  EXPECT_EQ(w[3], 0.0);
  double none[3] = {0.0, -1.0, 0.0};
  normalise_weights<4>(none, 3);
  for (double x : none) EXPECT_DOUBLE_EQ(x, 1.0 / 3);
  EXPECT_EQ(merge_weights(0.5, 0.25), 0.125);
}

}  // namespace
}  // namespace mcpl::nbp
