#pragma once
// Running a pose-estimation problem. Two ways, one result:
//   estimate_graph  the design as a Kahn process network on the runtime — Fig. 2's processes
//                   and channels, with the synthesize-time numbers of raster and pairwise cores
//                   — on either executor, profiled per channel;
//   estimate_fused  the same kernels called from plain loops (parallel over particles), no
//                   runtime: the baseline the runtime's overhead is measured against.
// Both give the same beliefs bit for bit (the same output_hash) for any executor, thread count
// and number of cores: every random draw comes from a keyed stream (problem.hpp), every sum is
// taken in one fixed order.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "mcpl/pose/problem.hpp"
#include "mcpl/runtime/analysis.hpp"
#include "mcpl/runtime/executor.hpp"

namespace mcpl::pose {

// Called after every iteration with its number (1-based), its wall time and each node's estimate.
using Progress = std::function<void(int iteration, double ms, const std::vector<Particle>& estimates)>;

struct EstimateResult {
  std::vector<Particle> estimates;              // per node, after the last iteration
  std::vector<std::vector<Particle>> beliefs;   // per node, after the last iteration
  std::vector<double> iteration_ms;             // wall time of each iteration
  std::uint64_t output_hash = 0;                // belief_hash(beliefs)
  std::uint64_t renders = 0;                    // raster-core evaluations
  std::optional<RunResult> run;                 // the graph's run (profile, trace), graph only
};

// What one iteration read and wrote, as the lowered design's region sees it (its inputs: the
// beliefs, the previous messages and the estimates; its outputs: the same, one iteration on):
// what `mcpl run --record` writes for the lowered design's testbench.
struct IterationRecord {
  int iteration = 0;
  const std::vector<std::vector<Particle>>& belief_in;
  const std::vector<Message>& messages_in;
  const std::vector<Particle>& estimates_in;
  const std::vector<std::vector<Particle>>& belief_out;
  const std::vector<Message>& messages_out;
  const std::vector<Particle>& estimates_out;
};
using IterationTap = std::function<void(const IterationRecord&)>;

EstimateResult estimate_fused(const Problem& p, int threads, const Progress& progress = {}, const IterationTap& tap = {});

struct GraphOptions {
  RunOptions run;  // executor, threads, trace
  // Particles per token on the per-particle streams (runtime/burst.hpp): 1, the FPGA's stream
  // and the only one a service record (run.record_service) takes; 0 for auto_burst(p); else 2
  // to kBurstMax, dividing M. The results do not depend on it.
  std::size_t burst = 1;
};
// Throws DeadlockError when the graph deadlocks (a FIFO depth too small for the design).
EstimateResult estimate_graph(const Problem& p, const GraphOptions& o, const Progress& progress = {});

// The graph estimate_graph runs, built and not run: its sink writes the estimates into `r` and
// calls (a copy of) `progress`; `r` must outlive a run of it. What `mcpl graph` describes.
// `b` particles a token on the per-particle streams (GraphOptions::burst; 1 by default: what the
// lowering, the hardware model and `mcpl graph` see).
Graph build_graph(const Problem& p, EstimateResult& r, const Progress& progress, std::size_t b = 1);
// The burst a CPU run takes: the largest that divides M, up to kBurstMax.
std::size_t auto_burst(const Problem& p);

// What the first paper says of this design's critical path, for the profile analysis to check
// (AnalysisOptions::claim): for NBP, Section 5.2's "the raster cores are the critical path";
// nothing for the particle filters, of which it claims nothing.
std::optional<BottleneckClaim> critical_path_claim(const Problem& p);

// Each model part's estimated camera_T_part from the nodes' estimates.
std::vector<Eigen::Isometry3d> part_poses(const Problem& p, const std::vector<Particle>& estimates);

// Median of a list (0 for none).
double median(std::vector<double> v);
// An iteration's time in steady state: the mean of the iterations but the first (the warm-up)
// and the last (in the graph, which overlaps consecutive iterations, nothing of a next one is
// done during it); of all of them when there are fewer than 4. The graph's iterations end at
// uneven intervals, and their median can read well below their mean: this is what a run of many
// iterations takes per iteration.
double steady_ms(const std::vector<double>& iteration_ms);

}  // namespace mcpl::pose
