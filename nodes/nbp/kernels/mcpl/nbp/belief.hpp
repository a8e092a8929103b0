#pragma once
// The weight merger, the message memory's normalisation, the belief update and the estimate
// (the first paper's Algorithms 1 and 2):
//   message weight  w_ts = w_unary * w_neigh                  (Datastream1 x Datastream2)
//   belief update   w_ts <- w_ts * phi_s(mu_ts)               (Datastream0), normalised per
//                   message, the T = k * M particles of the k incoming messages combined and
//                   resampled to M belief particles.
// Normalising each message first gives every neighbour the same say, whatever the scale of its
// unary and pairwise terms.
//
// Kernels: C++14, no allocation, loops bounded by MaxK (incoming messages of a node) and MaxM
// (particles of a message). The k messages lie one after another, M slots each, as the node's
// message memory holds them.
#include "mcpl/nbp/sampling.hpp"

namespace mcpl {
namespace nbp {

// The weight merger: Datastream1's unary times Datastream2's neighbour weight.
template <class S>
S merge_weights(S w_unary, S w_neigh) {
  return w_unary * w_neigh;
}

// The message memory's normalisation: w[0, n) to sum 1, a weight that is not positive and
// finite counted as 0; when none is usable (or the sum overflows), uniform.
template <int MaxM, class S>
void normalise_weights(S w[], int n) {
  const S zero = numeric::zero<S>();
  S total = zero;
  for (int i = 0; i < MaxM; ++i) {
    if (i >= n) break;
    if (!(w[i] > zero) || !numeric::isfinite(w[i])) w[i] = zero;
    total = total + w[i];
  }
  if (total > zero && numeric::isfinite(total)) {
    for (int i = 0; i < MaxM; ++i) {
      if (i >= n) break;
      w[i] = w[i] / total;
    }
  } else {
    const S uniform = numeric::one<S>() / numeric::from_int<S>(n);
    for (int i = 0; i < MaxM; ++i) {
      if (i >= n) break;
      w[i] = uniform;
    }
  }
}

// The belief update of a node over its k incoming messages of m particles each: particles,
// weights (w_ts) and belief_unary (phi_s of each) hold k * m slots, message after message.
// combined (k * m) and picks (m) are scratch; out receives the m new belief particles. Returns
// false (out untouched) when no particle carries weight (every product is zero, negative or not
// finite): the caller keeps the previous belief. Afterwards combined holds the combined,
// per-message normalised weights, for the estimate.
// Particles in the pose format P, weights in Wt.
template <int MaxK, int MaxM, class P, class S, class G>
bool belief_update(int k, int m, const DualQuat<P> particles[], const S weights[], const S belief_unary[], G& g, S combined[], int picks[],
                   DualQuat<P> out[]) {
  const S zero = numeric::zero<S>();
  int usable = 0;
  for (int msg = 0; msg < MaxK; ++msg) {
    if (msg >= k) break;
    const int at = msg * m;
    S total = zero;
    for (int i = 0; i < MaxM; ++i) {
      if (i >= m) break;
      const S w = weights[at + i] * belief_unary[at + i];
      combined[at + i] = (w > zero && numeric::isfinite(w)) ? w : zero;
      total = total + combined[at + i];
    }
    if (total > zero) {
      for (int i = 0; i < MaxM; ++i) {
        if (i >= m) break;
        combined[at + i] = combined[at + i] / total;
      }
      ++usable;
    }
  }
  if (usable == 0) return false;
  if (!resample_systematic<MaxK * MaxM, MaxM>(combined, k * m, picks, m, g)) return false;
  for (int i = 0; i < MaxM; ++i) {
    if (i >= m) break;
    out[i] = particles[picks[i]];
  }
  return true;
}

// The estimate: the slot of largest weight among weights[0, n) (the first on ties).
template <int MaxT, class S>
int estimate_slot(const S weights[], int n) {
  int best = 0;
  for (int i = 1; i < MaxT; ++i) {
    if (i >= n) break;
    if (weights[i] > weights[best]) best = i;
  }
  return best;
}

}  // namespace nbp
}  // namespace mcpl
