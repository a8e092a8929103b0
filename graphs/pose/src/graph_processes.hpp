#pragma once
// The processes of the streamed estimator (graph.cpp wires them): the tokens between them, the
// set-level processes written out (belief sampler, neighbour fetch, message memory, resampler,
// the estimates sink) and the per-particle stages as the runtime's adapters over their kernels
// (pairwise sampler, pairwise core, adder tree, weight merger; the raster core is
// nodes/raster's). Private to graphs/pose/src.
//
// The per-particle streams carry bursts of b particles (runtime/burst.hpp; b divides M): b = 1
// is the FPGA's stream, a particle a token, what the lowering, the service record and the
// hardware model see; a CPU run takes a larger b for fewer hand-overs, with the same results.
#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/nbp/cpu_bounds.hpp"
#include "mcpl/nbp/neighbour.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/runtime.hpp"
#include "mcpl/runtime/burst.hpp"

namespace mcpl::pose::stages {

struct BeliefToken {
  int iteration = 0;
  std::shared_ptr<const std::vector<Particle>> particles;
};
struct MessageToken {
  int iteration = 0;
  std::shared_ptr<const Message> message;
};
// A burst of mu_ts for one pairwise core, with the messages it scores them against.
struct PairJobs {
  Burst<raster::ParticleToken> mu;
  std::shared_ptr<const std::vector<std::shared_ptr<const Message>>> neighbours;
};
// What one core gives back for a burst: per job, per neighbour message, the core's partition
// of w_ut^(j) psi (per_job terms a job, one job after another).
struct PairTerms {
  std::uint32_t size = 0;
  std::array<std::uint32_t, kBurstMax> index{};
  std::size_t per_job = 0;
  std::vector<double> terms;
};
struct NeighbourToken {
  std::uint32_t index = 0;
  double w_neigh = 1;
};
struct WeightToken {
  std::uint32_t index = 0;
  double w = 0;      // w_unary * w_neigh
  double phi_s = 0;  // Datastream0's belief unary
};
struct EstimateToken {
  int iteration = 0;
  Particle estimate;
  std::shared_ptr<const std::vector<Particle>> belief;
  // When the resampler began its body and when it finished this iteration's belief: the sink
  // times iterations by these, not by when it got to run (it may run late, several at once).
  std::chrono::steady_clock::time_point started, done;
};

using Particles = Burst<raster::ParticleToken>;
using Unaries = Burst<raster::UnaryToken>;
using Neighbours = Burst<NeighbourToken>;
using Weights = Burst<WeightToken>;

inline std::size_t count(const Problem& p) { return static_cast<std::size_t>(p.particles()); }

// The set-level processes fire once per iteration: a whole set or message on their set ports,
// M / b bursts on their particle ports.
inline Rate per_set() { return Rate(1); }
inline Rate per_particle_set(const Problem& p, std::size_t b) { return Rate(static_cast<std::int64_t>(count(p) / b)); }

// Draws mu_ts from bel_s with the annealed jitter and sends it down the three datastreams.
class BeliefSampler final : public Process {
 public:
  In<BeliefToken> belief{this, "belief"};
  std::unique_ptr<In<BeliefToken>> neighbour_belief;  // bel_t, for the neighbour's proposal
  Out<Particles> ds0{this, "ds0"};
  Out<Particles> mu{this, "mu"};
  std::unique_ptr<Out<Particles>> ds1, ds2;
  BeliefSampler(const Problem& p, std::size_t e, std::size_t b) : p_(p), e_(e), b_(b) {
    if (p.streams[e].pairwise) {
      neighbour_belief = std::make_unique<In<BeliefToken>>(this, "neighbour_belief");
      ds1 = std::make_unique<Out<Particles>>(this, "ds1");
    }
    if (!p.streams[e].neighbours.empty()) ds2 = std::make_unique<Out<Particles>>(this, "ds2");
    for (PortBase* q : inputs()) q->set_rate(per_set());
    for (PortBase* q : outputs()) q->set_rate(per_particle_set(p, b));
  }
  std::string kind() const override { return "belief_sampler"; }
  Task run() override {
    const std::size_t m = count(p_);
    while (auto b = co_await belief.read()) {
      const int it = b->iteration + 1;
      std::optional<BeliefToken> nb;
      if (neighbour_belief) {
        nb = co_await neighbour_belief->read();
        if (!nb) co_return;
      }
      for (std::size_t first = 0; first < m; first += b_) {
        Particles t;
        for (std::size_t i = first; i < first + b_; ++i) {
          const Particle* other = nb ? &(*nb->particles)[i] : nullptr;
          t.push_back(raster::ParticleToken{static_cast<std::uint32_t>(i), sample_from_belief(p_, e_, it, i, (*b->particles)[i], other)});
        }
        co_await ds0.write(t);
        if (ds1) co_await ds1->write(t);
        if (ds2) co_await ds2->write(t);
        co_await mu.write(t);
      }
    }
  }

 private:
  const Problem& p_;
  std::size_t e_, b_;
};

// Datastream1's first stage: a pose of t compatible with mu_ts under the joint.
struct PairwiseSamplerKernel {
  const Problem* p;
  std::size_t e;
  raster::ParticleToken operator()(const raster::ParticleToken& t, Firing& at) const {
    const int it = static_cast<int>(at.index / count(*p)) + 1;
    return raster::ParticleToken{t.index, sample_compatible(*p, e, it, t.index, t.pose)};
  }
};
using PairwiseSampler = Map<Particles, Particles, Each<PairwiseSamplerKernel>>;

// Datastream2's fetch: the previous messages of the streams u -> t, then every mu_ts to each
// pairwise-potential core.
class NeighbourFetch final : public Process {
 public:
  In<Particles> mu{this, "mu"};
  std::vector<std::unique_ptr<In<MessageToken>>> messages;
  std::vector<std::unique_ptr<Out<PairJobs>>> cores;
  NeighbourFetch(const Problem& p, std::size_t e, int n_cores, std::size_t b) : p_(p), b_(b) {
    for (std::size_t u = 0; u < p.streams[e].neighbours.size(); ++u)
      messages.push_back(std::make_unique<In<MessageToken>>(this, "message" + std::to_string(u)));
    for (int c = 0; c < n_cores; ++c) cores.push_back(std::make_unique<Out<PairJobs>>(this, "core" + std::to_string(c)));
    for (PortBase* q : inputs()) q->set_rate(per_set());
    mu.set_rate(per_particle_set(p, b));
    for (PortBase* q : outputs()) q->set_rate(per_particle_set(p, b));
  }
  std::string kind() const override { return "neighbour_fetch"; }
  Task run() override {
    const std::size_t m = count(p_);
    for (int it = 1; it <= p_.iterations(); ++it) {
      auto nb = std::make_shared<std::vector<std::shared_ptr<const Message>>>();
      for (auto& in : messages) {
        auto t = co_await in->read();
        if (!t) co_return;
        nb->push_back(t->message);
      }
      for (std::size_t i = 0; i < m; i += b_) {
        auto t = co_await mu.read();
        if (!t) co_return;
        for (auto& c : cores) {
          PairJobs job{*t, nb};  // named: GCC 12 mishandles non-trivial temporaries in co_await
          co_await c->write(std::move(job));
        }
      }
    }
  }

 private:
  const Problem& p_;
  std::size_t b_;
};

// The pairwise core's work as its cost model prices it (the service record's `declared` clock):
// a constant per job and a price per psi evaluation, fitted to its measured CPU time on the
// clamp (15,360 jobs of 128 and 256 pairs: 17.5 and 32.1 us; docs/profiling.md).
inline std::chrono::nanoseconds pairwise_work(std::size_t pairs) {
  return std::chrono::nanoseconds(2'900 + static_cast<std::int64_t>(114.2 * static_cast<double>(pairs)));
}

// What pairwise core `core` of `cores` on stream e is expected to do in an iteration: M jobs,
// each its partition of every neighbour message.
inline std::chrono::nanoseconds pairwise_core_work(const Problem& p, std::size_t e, int core, int cores) {
  const int m = static_cast<int>(count(p));
  const nbp::Partition part = nbp::partition(m, core, cores);
  const std::size_t pairs = static_cast<std::size_t>(part.end - part.begin) * p.streams[e].neighbours.size();
  return static_cast<std::int64_t>(m) * pairwise_work(pairs);
}

// One pairwise-potential core: w_ut^(j) psi(mu_ts, mu_ut^(j)) over its partition of j.
struct PairwiseCoreKernel {
  const Problem* p;
  std::size_t e;
  int core, cores;
  std::vector<double> slots;  // scratch, kept between jobs
  PairTerms operator()(const PairJobs& jobs, Firing& at) {
    const Stream& s = p->streams[e];
    const PairwiseParams& pw = p->design.runtime.pairwise;
    PairTerms t;
    t.size = jobs.mu.size;
    std::size_t pairs = 0;  // a job's
    for (const auto& m : *jobs.neighbours) {
      const nbp::Partition part = nbp::partition(static_cast<int>(m->particles.size()), core, cores);
      pairs += static_cast<std::size_t>(part.end - part.begin);
    }
    t.per_job = pairs;
    t.terms.resize(pairs * t.size);
    double* out = t.terms.data();
    for (std::size_t j = 0; j < jobs.mu.size; ++j) {
      t.index[j] = jobs.mu[j].index;
      for (const auto& m : *jobs.neighbours) {
        const nbp::Partition part = nbp::partition(static_cast<int>(m->particles.size()), core, cores);
        slots.resize(m->particles.size());  // the core writes its partition's slots only
        nbp::pairwise_core<nbp::kCpuMaxParticles>(s.joint, s.s_is_parent, jobs.mu[j].pose, m->particles.data(), m->weights.data(), part,
                                                  pw.rotation_weight, pw.beta, slots.data());
        out = std::copy(slots.begin() + part.begin, slots.begin() + part.end, out);
      }
    }
    at.declare(static_cast<std::int64_t>(t.size) * pairwise_work(pairs));
    at.count(static_cast<std::uint32_t>(pairs * t.size));  // psi evaluations, for the FPGA's cycle model
    return t;
  }
};
using PairwiseCore = Map<PairJobs, PairTerms, PairwiseCoreKernel>;

// The adder tree: the cores' terms back into the M slots, summed in the fixed order, the
// product over the neighbour messages: w_neigh.
struct AdderTreeKernel {
  std::size_t m, neighbours;
  std::vector<double> slots;  // scratch: the M slots of one neighbour message
  Neighbours operator()(const std::vector<PairTerms>& parts, Firing&) {
    const std::size_t k = parts.size();
    slots.resize(m);
    Neighbours out;
    for (std::size_t j = 0; j < parts[0].size; ++j) {
      double w = 1.0;
      for (std::size_t u = 0; u < neighbours; ++u) {
        for (std::size_t c = 0; c < k; ++c) {
          const nbp::Partition part = nbp::partition(static_cast<int>(m), static_cast<int>(c), static_cast<int>(k));
          const auto len = static_cast<std::size_t>(part.end - part.begin);
          std::copy_n(parts[c].terms.begin() + static_cast<std::ptrdiff_t>(j * parts[c].per_job + u * len), len, slots.begin() + part.begin);
        }
        w *= nbp::adder_tree<nbp::kCpuMaxParticles>(slots.data(), static_cast<int>(m));
      }
      out.push_back(NeighbourToken{parts[0].index[j], w});
    }
    return out;
  }
};
using AdderTree = Gather<PairTerms, Neighbours, AdderTreeKernel>;

// w_ts = w_unary * w_neigh, with the belief unary riding along for the belief update. A stream
// without Datastream1 or Datastream2 has no such input (w_unary, w_neigh = 1).
struct WeightMergerKernel {
  Weights operator()(std::optional<Unaries>&& belief_unary, std::optional<Unaries>&& message_unary, std::optional<Neighbours>&& neighbour, Firing&) const {
    Weights out;
    for (std::size_t j = 0; j < belief_unary->size; ++j) {
      const double w_unary = message_unary ? (*message_unary)[j].phi : 1.0, w_neigh = neighbour ? (*neighbour)[j].w_neigh : 1.0;
      out.push_back(WeightToken{(*belief_unary)[j].index, w_unary * w_neigh, (*belief_unary)[j].phi});
    }
    return out;
  }
};
using WeightMerger = Zip<Weights, WeightMergerKernel, Unaries, Unaries, Neighbours>;

// The message memory of one stream: assembles m_ts^n, normalises it, and serves it to the
// belief update of s and (one iteration later) to the neighbour fetches that read it.
class MessageMemory final : public Process {
 public:
  In<Particles> mu{this, "mu"};
  In<Weights> weight{this, "weight"};
  Out<MessageToken> to_belief{this, "to_belief"};
  std::vector<std::unique_ptr<Out<MessageToken>>> to_fetch;
  MessageMemory(const Problem& p, std::size_t e, std::size_t readers, std::size_t b) : p_(p), e_(e), b_(b) {
    for (std::size_t r = 0; r < readers; ++r) to_fetch.push_back(std::make_unique<Out<MessageToken>>(this, "to_fetch" + std::to_string(r)));
    mu.set_rate(per_particle_set(p, b));
    weight.set_rate(per_particle_set(p, b));
    for (PortBase* q : outputs()) q->set_rate(per_set());  // to_fetch: the first ahead of iteration 1, none after the last
  }
  std::string kind() const override { return "message_memory"; }
  Task run() override {
    const std::size_t m = count(p_);
    if (!to_fetch.empty()) {
      auto m0 = std::make_shared<const Message>(initial_message(p_, e_));
      for (auto& o : to_fetch) {
        MessageToken tok{0, m0};
        co_await o->write(std::move(tok));
      }
    }
    for (int it = 1; it <= p_.iterations(); ++it) {
      auto msg = std::make_shared<Message>();
      msg->particles.resize(m);
      msg->weights.resize(m);
      msg->belief_unary.resize(m);
      for (std::size_t i = 0; i < m; i += b_) {
        auto x = co_await mu.read();
        auto w = co_await weight.read();
        if (!x || !w) co_return;
        for (const raster::ParticleToken& t : *x) msg->particles[t.index] = t.pose;
        for (const WeightToken& t : *w) {
          msg->weights[t.index] = t.w;
          msg->belief_unary[t.index] = t.phi_s;
        }
      }
      normalise_weights(msg->weights);
      std::shared_ptr<const Message> done = std::move(msg);
      {
        MessageToken tok{it, done};
        co_await to_belief.write(std::move(tok));
      }
      if (it < p_.iterations())
        for (auto& o : to_fetch) {
          MessageToken tok{it, done};
          co_await o->write(std::move(tok));
        }
    }
  }

 private:
  const Problem& p_;
  std::size_t e_, b_;
};

// The belief update of one node (Algorithm 2): its incoming messages combined and resampled to
// M particles, sent to the belief samplers of the streams about it for the next iteration.
class Resampler final : public Process {
 public:
  std::vector<std::unique_ptr<In<MessageToken>>> messages;
  std::vector<std::unique_ptr<Out<BeliefToken>>> to_samplers;
  Out<EstimateToken> estimate{this, "estimate"};
  std::vector<std::unique_ptr<Out<BeliefToken>>> to_neighbours;  // samplers of the streams s -> v
  Resampler(const Problem& p, std::size_t node) : p_(p), node_(node) {
    for (std::size_t k = 0; k < p.nodes[node].incoming.size(); ++k) {
      messages.push_back(std::make_unique<In<MessageToken>>(this, "message" + std::to_string(k)));
      to_samplers.push_back(std::make_unique<Out<BeliefToken>>(this, "belief" + std::to_string(k)));
    }
    for (std::size_t k = 0; k < outgoing(p, node).size(); ++k)
      to_neighbours.push_back(std::make_unique<Out<BeliefToken>>(this, "to_neighbour" + std::to_string(k)));
    for (PortBase* q : inputs()) q->set_rate(per_set());
    for (PortBase* q : outputs()) q->set_rate(per_set());
  }
  // The streams whose belief sampler also reads this node's belief (t = this node, t != s).
  static std::vector<std::size_t> outgoing(const Problem& p, std::size_t node) {
    std::vector<std::size_t> out;
    for (std::size_t e = 0; e < p.streams.size(); ++e)
      if (p.streams[e].pairwise && p.streams[e].from == node) out.push_back(e);
    return out;
  }
  std::string kind() const override { return "resampler"; }
  Task run() override {
    const auto started = std::chrono::steady_clock::now();
    auto belief = std::make_shared<std::vector<Particle>>(initial_belief(p_, node_));
    Particle est = belief->front();
    double est_w = 0;
    {
      std::shared_ptr<const std::vector<Particle>> b0 = belief;
      for (auto& o : to_samplers) {
        BeliefToken tok{0, b0};
        co_await o->write(std::move(tok));
      }
      for (auto& o : to_neighbours) {
        BeliefToken tok{0, b0};
        co_await o->write(std::move(tok));
      }
    }
    for (int it = 1; it <= p_.iterations(); ++it) {
      std::vector<std::shared_ptr<const Message>> held;
      std::vector<const Message*> in;
      for (auto& m : messages) {
        auto t = co_await m->read();
        if (!t) co_return;
        held.push_back(t->message);
        in.push_back(t->message.get());
      }
      auto next = std::make_shared<std::vector<Particle>>(*belief);
      update_belief(p_, node_, it, in, *next, est, est_w);
      const auto done = std::chrono::steady_clock::now();
      belief = next;
      std::shared_ptr<const std::vector<Particle>> out = belief;
      if (it < p_.iterations()) {
        for (auto& o : to_samplers) {
          BeliefToken tok{it, out};
          co_await o->write(std::move(tok));
        }
        for (auto& o : to_neighbours) {
          BeliefToken tok{it, out};
          co_await o->write(std::move(tok));
        }
      }
      EstimateToken tok{it, est, out, started, done};
      co_await estimate.write(std::move(tok));
    }
  }

 private:
  const Problem& p_;
  std::size_t node_;
};

// Collects every node's estimate per iteration: the iteration's wall time (from the last node's
// belief of the iteration before, or the first resampler's start, to the last node's belief of
// this one) and the progress.
class Estimates final : public Process {
 public:
  std::vector<std::unique_ptr<In<EstimateToken>>> nodes;
  Estimates(const Problem& p, EstimateResult& r, const Progress& progress) : p_(p), r_(r), progress_(progress) {
    for (std::size_t n = 0; n < p.nodes.size(); ++n) nodes.push_back(std::make_unique<In<EstimateToken>>(this, "node" + std::to_string(n)));
    for (PortBase* q : inputs()) q->set_rate(per_set());
  }
  std::string kind() const override { return "estimates"; }
  Task run() override {
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::time_point::max();
    std::vector<Particle> est(nodes.size());
    r_.beliefs.assign(nodes.size(), {});
    r_.iteration_ms.clear();  // a graph may run again
    for (int it = 1; it <= p_.iterations(); ++it) {
      std::chrono::steady_clock::time_point end = std::chrono::steady_clock::time_point::min();
      for (std::size_t n = 0; n < nodes.size(); ++n) {
        auto t = co_await nodes[n]->read();
        if (!t) co_return;
        est[n] = t->estimate;
        if (it == p_.iterations()) r_.beliefs[n] = *t->belief;
        if (it == 1) last = std::min(last, t->started);
        end = std::max(end, t->done);
      }
      const double ms = std::chrono::duration<double, std::milli>(end - last).count();
      last = end;
      r_.iteration_ms.push_back(ms);
      if (progress_) progress_(it, ms, est);
    }
    r_.estimates = est;
  }

 private:
  const Problem& p_;
  EstimateResult& r_;
  Progress progress_;  // a copy: callers may pass a temporary
};

}  // namespace mcpl::pose::stages
