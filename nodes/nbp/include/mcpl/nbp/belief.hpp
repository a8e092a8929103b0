#pragma once
// The weight merger and the belief update (the first paper's Algorithms 1 and 2):
//   message weight  w_ts = w_unary * w_neigh                  (Datastream1 x Datastream2)
//   belief update   w_ts <- w_ts * phi_s(mu_ts)               (Datastream0), normalised per
//                   message, the T = |rho(s)| * M particles combined and normalised, then
//                   resampled to M belief particles.
// Normalising each message first gives every neighbour the same say, whatever the scale of its
// unary and pairwise terms.
#include <cmath>
#include <cstddef>
#include <span>

#include "mcpl/nbp/sampling.hpp"

namespace mcpl::nbp {

// One incoming message of node s: its particles, its weights, and s's unary of each particle.
struct IncomingMessage {
  std::span<const DualQuat<double>> particles;
  std::span<const double> weights;     // w_ts = w_unary * w_neigh
  std::span<const double> belief_unary; // phi_s(mu_ts)
};

// combined: scratch of the total particle count (sum of the messages' sizes); picks: scratch of
// out.size(). Returns false when no particle carries weight (every product is zero, negative or
// not finite): the caller keeps the previous belief.
template <class G>
bool belief_update(std::span<const IncomingMessage> messages, G& g, std::span<double> combined, std::span<std::size_t> picks,
                   std::span<DualQuat<double>> out) {
  std::size_t at = 0;
  std::size_t usable = 0;
  for (const IncomingMessage& m : messages) {
    double total = 0;
    for (std::size_t i = 0; i < m.particles.size(); ++i) {
      const double w = m.weights[i] * m.belief_unary[i];
      combined[at + i] = (w > 0 && std::isfinite(w)) ? w : 0.0;
      total += combined[at + i];
    }
    if (total > 0) {
      for (std::size_t i = 0; i < m.particles.size(); ++i) combined[at + i] /= total;
      ++usable;
    }
    at += m.particles.size();
  }
  if (usable == 0) return false;
  if (!resample_systematic(std::span<const double>(combined.data(), at), picks, g)) return false;
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::size_t idx = picks[k];
    for (const IncomingMessage& m : messages) {
      if (idx < m.particles.size()) {
        out[k] = m.particles[idx];
        break;
      }
      idx -= m.particles.size();
    }
  }
  return true;
}

}  // namespace mcpl::nbp
