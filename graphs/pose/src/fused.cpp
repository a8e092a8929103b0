// The fused-loop estimator: Algorithms 1-3 as plain loops over the same kernels the graph's
// processes call, parallel over (stream, particle) with oneTBB. No channels, no processes.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/pose/estimator.hpp"

namespace mcpl::pose {

namespace {

struct Scratch {
  explicit Scratch(int window) : mem(window) {}
  raster::RasterMemory<double> mem;
  std::vector<double> slots;
};

}  // namespace

EstimateResult estimate_fused(const Problem& p, int threads, const Progress& progress, const IterationTap& tap) {
  const std::size_t m = static_cast<std::size_t>(p.particles());
  const std::size_t streams = p.streams.size();
  const int cores = std::max(1, p.design.synth.pairwise_cores);
  EstimateResult r;
  std::vector<std::vector<Particle>> belief(p.nodes.size());
  for (std::size_t n = 0; n < p.nodes.size(); ++n) belief[n] = initial_belief(p, n);
  std::vector<Message> prev(streams), next(streams);
  for (std::size_t e = 0; e < streams; ++e) {
    prev[e] = initial_message(p, e);
    next[e].particles.resize(m);
    next[e].weights.resize(m);
    next[e].belief_unary.resize(m);
  }
  std::vector<Particle> estimates(p.nodes.size());
  std::vector<double> estimate_weight(p.nodes.size(), 0.0);
  for (std::size_t n = 0; n < p.nodes.size(); ++n) estimates[n] = belief[n].front();

  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<Scratch> scratch([&] { return Scratch(p.design.synth.raster_memory); });
  std::uint64_t renders_per_iteration = 0;
  for (const Stream& s : p.streams) renders_per_iteration += m * (s.pairwise ? 2 : 1);

  std::vector<std::vector<Particle>> belief_in;
  std::vector<Particle> estimates_in;
  for (int it = 1; it <= p.iterations(); ++it) {
    const auto t0 = std::chrono::steady_clock::now();
    if (tap) {
      belief_in = belief;
      estimates_in = estimates;
    }
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, streams * m, 8), [&](const tbb::blocked_range<std::size_t>& range) {
        Scratch& sc = scratch.local();
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const std::size_t e = k / m, i = k % m;
          const Stream& s = p.streams[e];
          // Belief sampler, then the three datastreams, then the weight merger.
          const Particle mu = sample_from_belief(p, e, it, i, belief[s.to][i], s.pairwise ? &belief[s.from][i] : nullptr);
          const double phi_s = raster::evaluate_unary(*p.nodes[s.to].unary, {static_cast<std::uint32_t>(i), mu}, sc.mem).phi;  // Datastream0
          double w_unary = 1.0;
          if (s.pairwise) {  // Datastream1
            const Particle xt = sample_compatible(p, e, it, i, mu);
            w_unary = raster::evaluate_unary(*p.nodes[s.from].unary, {static_cast<std::uint32_t>(i), xt}, sc.mem).phi;
          }
          double w_neigh = 1.0;
          if (!s.neighbours.empty()) {  // Datastream2
            std::vector<const Message*> nb;
            nb.reserve(s.neighbours.size());
            for (std::size_t u : s.neighbours) nb.push_back(&prev[u]);
            w_neigh = neighbour_weight(p, e, mu, nb, cores, sc.slots);
          }
          next[e].particles[i] = mu;
          next[e].weights[i] = w_unary * w_neigh;
          next[e].belief_unary[i] = phi_s;
        }
      });
    });
    for (std::size_t e = 0; e < streams; ++e) normalise_weights(next[e].weights);  // the message memory
    for (std::size_t n = 0; n < p.nodes.size(); ++n) {
      std::vector<const Message*> in;
      for (std::size_t e : p.nodes[n].incoming) in.push_back(&next[e]);
      update_belief(p, n, it, in, belief[n], estimates[n], estimate_weight[n]);
    }
    if (tap) tap(IterationRecord{it, belief_in, prev, estimates_in, belief, next, estimates});
    std::swap(prev, next);
    r.renders += renders_per_iteration;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.iteration_ms.push_back(ms);
    if (progress) progress(it, ms, estimates);
  }
  r.estimates = estimates;
  r.beliefs = std::move(belief);
  r.output_hash = belief_hash(r.beliefs);
  return r;
}

std::vector<Eigen::Isometry3d> part_poses(const Problem& p, const std::vector<Particle>& estimates) {
  std::vector<Eigen::Isometry3d> out;
  for (const PartMap& pm : p.parts) out.push_back(geometry::to_isometry(estimates[pm.node]) * pm.node_T_part);
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace mcpl::pose
