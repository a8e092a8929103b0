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
  for (std::size_t m : {1u, 7u, 256u, 1000u})
    for (std::size_t cores = 1; cores <= 9; ++cores) {
      std::size_t next = 0;
      for (std::size_t c = 0; c < cores; ++c) {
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
  const std::size_t M = 256;
  const auto x_s = geometry::random_pose<double>(rng, {-0.1, -0.1, 0.6}, {0.1, 0.1, 0.8});
  std::vector<DualQuat<double>> x_t;
  std::vector<double> w;
  for (std::size_t k = 0; k < M; ++k) {
    x_t.push_back(geometry::perturb(pairwise_sample(j, x_s, true, rng), rng, 0.01, 0.1));
    w.push_back(rng.uniform());
  }
  double reference = 0;
  std::vector<double> plain(M);
  for (std::size_t k = 0; k < M; ++k) plain[k] = w[k] * pairwise_potential(j, x_s, x_t[k], 0.1, 50.0);
  for (double t : plain) reference += t;
  double first = -1;
  for (std::size_t cores : {1u, 2u, 3u, 4u, 7u, 16u}) {
    std::vector<double> terms(M, -1.0);
    for (std::size_t c = 0; c < cores; ++c)
      pairwise_core<double>(j, true, x_s, x_t, w, partition(M, c, cores), 0.1, 50.0, terms);
    const double sum = adder_tree<double>(terms);
    if (first < 0) first = sum;
    EXPECT_EQ(sum, first) << cores << " cores";  // bit for bit
    EXPECT_NEAR(sum, reference, 1e-12 * M);
  }
  EXPECT_GT(first, 0.0);
}

}  // namespace
}  // namespace mcpl::nbp
