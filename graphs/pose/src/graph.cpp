// The streamed estimator: the first paper's Fig. 2 as a Kahn process network. Per message
// stream t -> s (a directed edge; a filter's own loop for the particle filters):
//
//   s/resampler --belief--> S/belief_sampler --ds0--> S/belief_unary (R raster cores) ------------+
//                                  |  --ds1--> S/pairwise_sampler --> S/message_unary (R cores) ---+--> S/weight_merger
//                                  |  --ds2--> S/neighbour_fetch --> S/pairwise_core/0..P-1 --> S/adder_tree --+      |
//                                  +--mu---------------------------------------------------------> S/message_memory <-+
//   S/message_memory --message--> s/resampler, and --> the neighbour_fetch of every stream s -> v (v != t)
//   s/resampler --estimate--> estimates (the sink that times iterations and reports progress)
//
// Datastream0 is belief_unary, Datastream1 pairwise_sampler + message_unary, Datastream2
// neighbour_fetch + pairwise cores + adder tree (Section 4.1). The particle filters use the same
// processes with Datastream0 only (Fig. 5).
#include <algorithm>
#include <array>
#include <chrono>
#include <string>

#include "graph_processes.hpp"

namespace mcpl::pose {

namespace {

using namespace stages;

// The depth of the channel leaving `port` ("process.port"): synth.yaml's fifo_depths by that name,
// else its "default". In particles: a channel of bursts of b holds ceil(depth / b) of them, never
// fewer particles than the design's FIFO.
std::size_t depth_of(const Problem& p, const PortBase& from, std::size_t b) {
  const auto& d = p.design.synth.fifo_depths;
  std::size_t depth = 16;
  if (auto it = d.find(from.full_name()); it != d.end()) depth = it->second;
  else if (auto it2 = d.find("default"); it2 != d.end()) depth = it2->second;
  return (depth + b - 1) / b;
}

template <class T>
void link(GraphBuilder& g, const Problem& p, std::size_t b, Out<T>& from, In<T>& to) {
  g.connect(from, to, depth_of(p, from, b));
}

// A channel of whole particle sets or messages: synth.yaml's fifo_depths by its port, else 2
// (one set ahead at most; the default, sized for per-particle streams, does not apply).
template <class T>
void link_sets(GraphBuilder& b, const Problem& p, Out<T>& from, In<T>& to) {
  const auto& d = p.design.synth.fifo_depths;
  const auto it = d.find(from.full_name());
  b.connect(from, to, it != d.end() ? it->second : 2);
}

// A pairwise core's priority (GraphBuilder::set_priority): its expected work per iteration in
// microseconds, from the cost model the service record's declared clock uses, so that of the
// cores runnable at once a free thread takes the longest serial chain first (the longest-
// processing-time rule). A stream's pairwise core does its M jobs one after another while the
// raster stages split theirs over R cores: left to the scheduler's order, a pairwise core is what
// ends an iteration alone while the other threads idle (docs/performance.md). The raster cores
// keep no priority: ranking them too cost more than it gained (measured there).
unsigned priority_of(std::chrono::nanoseconds per_iteration) {
  const auto us = per_iteration.count() / 1000;
  return static_cast<unsigned>(std::clamp<std::int64_t>(us, 1, 1'000'000));
}

}  // namespace

std::size_t auto_burst(const Problem& p) { return burst_dividing(stages::count(p)); }

Graph build_graph(const Problem& p, EstimateResult& r, const Progress& progress, std::size_t b) {
  if (b < 1 || b > kBurstMax || stages::count(p) % b != 0)
    throw GraphError("burst of " + std::to_string(b) + " particles: it must be 1 to " + std::to_string(kBurstMax) + " and divide the " +
                     std::to_string(stages::count(p)) + " particles per message");
  GraphBuilder g(to_string(p.design.synth.algorithm) + ":" + p.model.name());
  const std::size_t streams = p.streams.size();
  const auto R = static_cast<std::size_t>(p.design.synth.raster_cores);
  const int P_all = std::max(1, p.design.synth.pairwise_cores);
  // Channels inside replicated stages: by their producing port too, else the default.
  const DepthOf internal_depth = [&p, b](const PortBase& from) { return depth_of(p, from, b); };

  std::vector<BeliefSampler*> samplers(streams);
  std::vector<MessageMemory*> memories(streams);
  std::vector<NeighbourFetch*> fetches(streams, nullptr);
  // Who reads each stream's message one iteration later: (fetch of stream f, its input slot).
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> readers(streams);
  for (std::size_t f = 0; f < streams; ++f)
    for (std::size_t k = 0; k < p.streams[f].neighbours.size(); ++k) readers[p.streams[f].neighbours[k]].push_back({f, k});

  for (std::size_t e = 0; e < streams; ++e) {
    const Stream& s = p.streams[e];
    const std::string S = s.name + "/";
    BeliefSampler& bs = g.add<BeliefSampler>(S + "belief_sampler", p, e, b);
    samplers[e] = &bs;
    // The stream's processes are drawn together (Profile::to_dot).
    const auto cluster = [&g, &s](const Process& q) { g.set_cluster(q, s.name); };
    const auto cluster_stage = [&cluster](const auto& stage) {
      for (const Process* q : stage.members()) cluster(*q);
    };
    cluster(bs);
    const auto R_of = [&](const std::string& stage) { return static_cast<std::size_t>(stage_replicas(p, stage, static_cast<int>(R))); };
    auto bu = replicate<raster::RasterBurstProcess>(g, S + "belief_unary", R_of(S + "belief_unary"), internal_depth, "raster_core",
                                                    Each<raster::RasterCoreKernel>{raster::RasterCoreKernel(p.nodes[s.to].unary)});
    cluster_stage(bu);
    link(g, p, b, bs.ds0, bu.in);
    WeightMerger& wm = g.add<WeightMerger>(S + "weight_merger", "weight_merger",
                                           std::array<std::string, 3>{"belief_unary", s.pairwise ? "message_unary" : "", s.neighbours.empty() ? "" : "w_neigh"},
                                           WeightMergerKernel{});
    cluster(wm);
    link(g, p, b, bu.out, wm.input<0>());
    if (s.pairwise) {
      PairwiseSampler& ps = g.add<PairwiseSampler>(S + "pairwise_sampler", "pairwise_sampler", Each<PairwiseSamplerKernel>{PairwiseSamplerKernel{&p, e}});
      cluster(ps);
      link(g, p, b, *bs.ds1, ps.in);
      auto mu = replicate<raster::RasterBurstProcess>(g, S + "message_unary", R_of(S + "message_unary"), internal_depth, "raster_core",
                                                      Each<raster::RasterCoreKernel>{raster::RasterCoreKernel(p.nodes[s.from].unary)});
      cluster_stage(mu);
      link(g, p, b, ps.out, mu.in);
      link(g, p, b, mu.out, wm.input<1>());
    }
    if (!s.neighbours.empty()) {
      const int P = stage_replicas(p, S + "pairwise_core", P_all);
      NeighbourFetch& nf = g.add<NeighbourFetch>(S + "neighbour_fetch", p, e, P, b);
      fetches[e] = &nf;
      cluster(nf);
      link(g, p, b, *bs.ds2, nf.mu);
      AdderTree& at = g.add<AdderTree>(S + "adder_tree", "adder_tree", static_cast<std::size_t>(P), "core",
                                       AdderTreeKernel{count(p), s.neighbours.size(), {}});
      cluster(at);
      ProcessGroup cores{S + "pairwise_core", {}, "", ""};
      for (int c = 0; c < P; ++c) {
        PairwiseCore& pc = g.add<PairwiseCore>(S + "pairwise_core/" + std::to_string(c), "pairwise_core", PairwiseCoreKernel{&p, e, c, P, {}});
        cluster(pc);
        g.set_priority(pc, priority_of(pairwise_core_work(p, e, c, P)));
        cores.replicas.push_back(pc.name());
        link(g, p, b, *nf.cores[static_cast<std::size_t>(c)], pc.in);
        link(g, p, b, pc.out, *at.ins[static_cast<std::size_t>(c)]);
      }
      g.add_group(std::move(cores));  // the cores split every job (no distribute or collect)
      link(g, p, b, at.out, wm.input<2>());
    }
    MessageMemory& mm = g.add<MessageMemory>(S + "message_memory", p, e, readers[e].size(), b);
    memories[e] = &mm;
    cluster(mm);
    link(g, p, b, bs.mu, mm.mu);
    link(g, p, b, wm.out, mm.weight);
  }
  for (std::size_t e = 0; e < streams; ++e)
    for (std::size_t r2 = 0; r2 < readers[e].size(); ++r2) {
      const auto [f, k] = readers[e][r2];
      link_sets(g, p, *memories[e]->to_fetch[r2], *fetches[f]->messages[k]);
    }
  Estimates& sink = g.add<Estimates>("estimates", p, r, progress);
  for (std::size_t n = 0; n < p.nodes.size(); ++n) {
    Resampler& rs = g.add<Resampler>(p.nodes[n].name + "/resampler", p, n);
    const auto& in = p.nodes[n].incoming;
    for (std::size_t k = 0; k < in.size(); ++k) {
      link_sets(g, p, memories[in[k]]->to_belief, *rs.messages[k]);
      link_sets(g, p, *rs.to_samplers[k], samplers[in[k]]->belief);
    }
    link_sets(g, p, rs.estimate, *sink.nodes[n]);
    const auto out = Resampler::outgoing(p, n);
    for (std::size_t k = 0; k < out.size(); ++k) link_sets(g, p, *rs.to_neighbours[k], *samplers[out[k]]->neighbour_belief);
  }
  return std::move(g).build();
}

EstimateResult estimate_graph(const Problem& p, const GraphOptions& o, const Progress& progress) {
  EstimateResult r;
  if (o.burst != 1 && o.run.record_service)
    throw GraphError("a service record needs the hardware's stream, a particle a token: run with a burst of 1, not " + std::to_string(o.burst));
  Graph graph = build_graph(p, r, progress, o.burst == 0 ? auto_burst(p) : o.burst);
  RunOptions ro = o.run;
  ro.seed = p.seed();
  RunResult run_result = run(graph, ro);
  if (!run_result.ok()) throw DeadlockError(*run_result.deadlock);
  std::uint64_t per_iteration = 0;
  for (const Stream& s : p.streams) per_iteration += count(p) * (s.pairwise ? 2 : 1);
  r.renders = per_iteration * static_cast<std::uint64_t>(p.iterations());
  r.output_hash = belief_hash(r.beliefs);
  r.run = std::move(run_result);
  return r;
}

}  // namespace mcpl::pose
