#pragma once
// The example graph: a particle filter tracking a target that moves on a circle, from noisy
// 2-D position measurements. It is small, but it has what the perception graphs have: a
// replicated likelihood stage (the "raster cores"), a feedback loop through the resampler, a
// per-process and a per-token random stream, and a result that can be checked (the RMSE
// against the true track). The demo runs it and prints its profile.
#include <cstdint>
#include <vector>

#include "mcpl/runtime.hpp"

namespace mcpl::example {

struct TrackingConfig {
  int frames = 60;
  int particles = 512;
  int replicas = 2;           // copies of the likelihood stage
  int likelihood_work = 400;  // synthetic work per particle (iterations), to make the stage compute-bound
  std::size_t depth = 16;     // depth of the particle streams
  double measurement_sigma = 0.05;
  double motion_sigma = 0.08;
};

struct TrackingResult {
  std::vector<double> estimate_x, estimate_y, truth_x, truth_y;
  double rmse = 0;
  std::uint64_t output_hash = 0;  // of every estimate's bits, for determinism checks
};

// Builds the graph; the result is filled in when it runs.
Graph build_tracking_graph(const TrackingConfig& cfg, TrackingResult& out);

}  // namespace mcpl::example
