// The pairwise cores and the adder tree: the neighbour weight is the same bits for any number of
// cores, and equals the plain sum up to rounding.
#include <gtest/gtest.h>

#include <vector>

#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/joint_model.hpp"
#include "mcpl/nbp/neighbour.hpp"
#include "mcpl/nbp/sampling.hpp"
#include "mcpl/runtime/rng.hpp"

namespace mcpl::nbp {
namespace {

TEST(Partition, CoversTheRangeOnceInOrder) {
  for (int m : {1, 7, 256, 1000})
    for (int cores = 1; cores <= 9; ++cores) {
      int next = 0;
      for (int c = 0; c < cores; ++c) {
        const Partition p = partition(m, c, cores);
        EXPECT_EQ(p.begin, next);
        EXPECT_GE(p.end, p.begin);
        EXPECT_LE(p.end - p.begin, m / cores + 1);
        next = p.end;
      }
      EXPECT_EQ(next, m);
    }
}

TEST(NeighbourWeight, IsTheSameBitsForAnyNumberOfPairwiseCores) {
  model::LoadOptions lo;
  lo.load_meshes = false;
  const auto m = model::load_urdf(std::string(MCPL_SOURCE_DIR) + "/data/objects/red_pliers/red_pliers.urdf", lo);
  const auto& e = m.edge("red_pliers_pivot");
  const JointModel<double> j = joint_model(e);
  Rng rng(9);
  const int M = 256;
  const auto x_s = geometry::random_pose<double>(rng, {-0.1, -0.1, 0.6}, {0.1, 0.1, 0.8});
  std::vector<DualQuat<double>> x_t;
  std::vector<double> w;
  for (int k = 0; k < M; ++k) {
    x_t.push_back(geometry::perturb(pairwise_sample(j, x_s, true, rng), rng, 0.01, 0.1));
    w.push_back(rng.uniform());
  }
  double reference = 0;
  std::vector<double> plain(M);
  for (std::size_t k = 0; k < plain.size(); ++k) plain[k] = w[k] * pairwise_potential(j, x_s, x_t[k], 0.1, 50.0);
  for (double t : plain) reference += t;
  double first = -1;
  for (int cores : {1, 2, 3, 4, 7, 16}) {
    std::vector<double> terms(M, -1.0);
    for (int c = 0; c < cores; ++c) pairwise_core<M>(j, true, x_s, x_t.data(), w.data(), partition(M, c, cores), 0.1, 50.0, terms.data());
    const double sum = adder_tree<M>(terms.data(), M);
    if (first < 0) first = sum;
    EXPECT_EQ(sum, first) << cores << " cores";  // bit for bit
    EXPECT_NEAR(sum, reference, 1e-12 * M);
  }
  EXPECT_GT(first, 0.0);
}

// The tree's order is that of a hardware adder tree over the next power of two: pairs, then
// pairs of pairs, the missing inputs zero. Values chosen so that each association rounds
// differently from a left-to-right sum.
TEST(AdderTree, SumsLevelByLevelInAFixedOrder) {
  const double big = 1e16, one = 1.0;
  {
    double v[5] = {big, one, -big, one, one};
    // ((big + 1) + (-big + 1)) + 1: big + 1 rounds to big, -big + 1 to -big, so 0 + 1.
    EXPECT_EQ(adder_tree<8>(v, 5), 1.0);
    double left = 0;
    for (double x : {big, one, -big, one, one}) left += x;
    EXPECT_EQ(left, 2.0);  // a different order, a different result: the test can tell them apart
  }
  {
    double v[3] = {one, one, big};
    EXPECT_EQ(adder_tree<4>(v, 3), big + 2.0);  // (1 + 1) + big
  }
  double single[1] = {3.5};
  EXPECT_EQ(adder_tree<1>(single, 1), 3.5);
  EXPECT_EQ(adder_tree<4>(single, 0), 0.0);
  // Exact sums: every size up to 70, against the closed form.
  for (int n = 1; n <= 70; ++n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i + 1;
    EXPECT_EQ(adder_tree<128>(v.data(), n), n * (n + 1) / 2.0) << n;
  }
}

}  // namespace
}  // namespace mcpl::nbp
