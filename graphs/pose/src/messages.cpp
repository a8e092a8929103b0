// The messages of NBP and the belief update, over the kernels of nodes/nbp: Datastream2's
// neighbour weight, the message memory's normalisation, the belief update and its estimate, and
// the hash of the final beliefs.
#include "mcpl/pose/problem.hpp"

#include <cstring>

#include "mcpl/nbp/belief.hpp"
#include "mcpl/nbp/cpu_bounds.hpp"
#include "mcpl/nbp/neighbour.hpp"

namespace mcpl::pose {

double neighbour_weight(const Problem& p, std::size_t stream, const Particle& mu, const std::vector<const Message*>& neighbours, int cores,
                        std::vector<double>& slots) {
  const Stream& s = p.streams[stream];
  const PairwiseParams& pw = p.design.runtime.pairwise;
  double w = 1.0;
  for (const Message* m : neighbours) {
    const int n = static_cast<int>(m->particles.size());
    slots.resize(m->particles.size());
    for (int c = 0; c < cores; ++c)
      nbp::pairwise_core<nbp::kCpuMaxParticles>(s.joint, s.s_is_parent, mu, m->particles.data(), m->weights.data(), nbp::partition(n, c, cores),
                                                pw.rotation_weight, pw.beta, slots.data());
    w *= nbp::adder_tree<nbp::kCpuMaxParticles>(slots.data(), n);
  }
  return w;
}

Message initial_message(const Problem& p, std::size_t stream) {
  Message m;
  m.particles = initial_belief(p, p.streams[stream].to);
  m.weights.assign(m.particles.size(), 1.0 / static_cast<double>(m.particles.size()));
  m.belief_unary.assign(m.particles.size(), 1.0);
  return m;
}

void normalise_weights(std::vector<double>& w) { nbp::normalise_weights<nbp::kCpuMaxParticles>(w.data(), static_cast<int>(w.size())); }

bool update_belief(const Problem& p, std::size_t node, int iteration, const std::vector<const Message*>& incoming, std::vector<Particle>& belief,
                   Particle& estimate, double& estimate_weight) {
  // The node's message memory: its k incoming messages one after another, M slots each.
  const std::size_t m = belief.size(), k = incoming.size();
  std::vector<Particle> particles;
  std::vector<double> weights, unary;
  particles.reserve(k * m);
  weights.reserve(k * m);
  unary.reserve(k * m);
  for (const Message* msg : incoming) {
    particles.insert(particles.end(), msg->particles.begin(), msg->particles.end());
    weights.insert(weights.end(), msg->weights.begin(), msg->weights.end());
    unary.insert(unary.end(), msg->belief_unary.begin(), msg->belief_unary.end());
  }
  std::vector<double> combined(k * m);
  std::vector<int> picks(m);
  std::vector<Particle> next(m);
  Rng g = particle_rng(p.seed(), Draw::resampler, node, iteration, 0);
  if (!nbp::belief_update<nbp::kCpuMaxMessages, nbp::kCpuMaxParticles>(static_cast<int>(k), static_cast<int>(m), particles.data(), weights.data(),
                                                                        unary.data(), g, combined.data(), picks.data(), next.data()))
    return false;
  const int best = nbp::estimate_slot<nbp::kCpuMaxMessages * nbp::kCpuMaxParticles>(combined.data(), static_cast<int>(k * m));
  estimate = particles[static_cast<std::size_t>(best)];
  estimate_weight = combined[static_cast<std::size_t>(best)];
  belief = std::move(next);
  return true;
}

std::uint64_t belief_hash(const std::vector<std::vector<Particle>>& beliefs) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto eat = [&](double x) {
    unsigned char b[sizeof(double)];
    std::memcpy(b, &x, sizeof x);
    for (unsigned char c : b) {
      h ^= c;
      h *= 0x100000001b3ULL;
    }
  };
  for (const auto& node : beliefs)
    for (const Particle& q : node) {
      for (double x : {q.real.w, q.real.x, q.real.y, q.real.z, q.dual.w, q.dual.x, q.dual.y, q.dual.z}) eat(x);
    }
  return h;
}

}  // namespace mcpl::pose
