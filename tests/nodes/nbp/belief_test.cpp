// The belief update: the unary selects particles, every neighbour's message has the same say,
// and a belief with no usable weight is reported, not invented.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "mcpl/nbp/belief.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::nbp {
namespace {

DualQuat<double> at_x(double x) { return geometry::from_translation(Vec3<double>{x, 0, 0}); }

TEST(BeliefUpdate, TheUnaryPicksTheParticlesAndMessagesAreNormalisedApart) {
  Rng rng(1);
  // Message a: particles at x = 0..9, flat weights, a unary that likes x = 3 only.
  // Message b: particles at x = 100..109, weights 1000 times larger, a unary that likes 105.
  std::vector<DualQuat<double>> pa, pb;
  std::vector<double> wa(10, 1.0), wb(10, 1000.0), ua(10, 1e-6), ub(10, 1e-6);
  for (int i = 0; i < 10; ++i) {
    pa.push_back(at_x(i));
    pb.push_back(at_x(100 + i));
  }
  ua[3] = 1.0;
  ub[5] = 1.0;
  const IncomingMessage msgs[] = {{pa, wa, ua}, {pb, wb, ub}};
  std::vector<double> combined(20);
  std::vector<std::size_t> picks(100);
  std::vector<DualQuat<double>> out(100);
  ASSERT_TRUE(belief_update<Rng>(msgs, rng, combined, picks, out));
  std::map<int, int> count;
  for (const auto& x : out) ++count[static_cast<int>(std::lround(geometry::translation(x).x))];
  // Half the belief from each message (normalised apart), each at its unary's favourite.
  EXPECT_NEAR(count[3], 50, 1);
  EXPECT_NEAR(count[105], 50, 1);
}

TEST(BeliefUpdate, NoUsableWeightIsReported) {
  Rng rng(2);
  std::vector<DualQuat<double>> p(4, at_x(0));
  std::vector<double> w(4, 1.0), zero(4, 0.0);
  const IncomingMessage msgs[] = {{p, w, zero}};
  std::vector<double> combined(4);
  std::vector<std::size_t> picks(4);
  std::vector<DualQuat<double>> out(4, at_x(7));
  EXPECT_FALSE(belief_update<Rng>(msgs, rng, combined, picks, out));
  EXPECT_EQ(geometry::translation(out[0]).x, 7.0);  // untouched
}

}  // namespace
}  // namespace mcpl::nbp
