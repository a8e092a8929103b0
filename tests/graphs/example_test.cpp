// The example tracking graph: it tracks, and it gives the same bits on every executor and
// every replication factor.
#include <gtest/gtest.h>

#include "example/tracking.hpp"

namespace mcpl::example {
namespace {

std::uint64_t run_hash(const TrackingConfig& cfg, ExecutorKind k, int threads, double* rmse = nullptr) {
  TrackingResult res;
  Graph g = build_tracking_graph(cfg, res);
  RunOptions o;
  o.executor = k;
  o.threads = threads;
  o.seed = 3;
  auto r = run(g, o);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(res.estimate_x.size(), static_cast<std::size_t>(cfg.frames));
  if (rmse) *rmse = res.rmse;
  return res.output_hash;
}

TEST(TrackingExample, TracksTheTargetBetterThanTheRawMeasurements) {
  TrackingConfig cfg;
  cfg.frames = 40;
  cfg.particles = 256;
  cfg.likelihood_work = 20;
  double rmse = 0;
  run_hash(cfg, ExecutorKind::sequential, 1, &rmse);
  EXPECT_LT(rmse, cfg.measurement_sigma * std::sqrt(2.0));
}

TEST(TrackingExample, SameBitsOnEveryExecutorAndReplication) {
  TrackingConfig cfg;
  cfg.frames = 15;
  cfg.particles = 128;
  cfg.likelihood_work = 10;
  cfg.replicas = 1;
  const std::uint64_t ref = run_hash(cfg, ExecutorKind::sequential, 1);
  for (int k : {1, 2, 4})
    for (int t : {1, 2}) {
      cfg.replicas = k;
      EXPECT_EQ(run_hash(cfg, ExecutorKind::tbb, t), ref) << "replicas " << k << " threads " << t;
    }
}

TEST(TrackingExample, RejectsNonPositiveSizes) {
  TrackingConfig cfg;
  TrackingResult res;
  cfg.particles = 0;
  EXPECT_THROW(build_tracking_graph(cfg, res), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::example
