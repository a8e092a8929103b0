#pragma once
// The samplers of PMPNBP (the first paper's Algorithms 1-2) as kernels: the pairwise sampler
// (a pose of t compatible with a pose of s under the joint), the belief sampler's jitter, and
// the resampler (importance resampling of T weighted particles down to M). Engines are anything
// with `double uniform()` and `double normal()` (mcpl::Rng).
//
// Kernels: C++14, no allocation, loops bounded by the template sizes (MaxT weighted particles
// in, MaxM drawn). The annealing schedule of the jitter is the host's (schedule.hpp): a kernel
// takes the iteration's sigmas as numbers.
#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/pairwise.hpp"

namespace mcpl {
namespace nbp {

// A compatible pose for the other end of the joint: the joint value uniform in its range
// (a full turn for a continuous joint). s_is_parent: the given pose is the joint's parent.
// Draws one uniform (none for a fixed joint).
template <class S, class G>
DualQuat<S> pairwise_sample(const JointModel<S>& j, const DualQuat<S>& x_s, bool s_is_parent, G& g) {
  S q = numeric::zero<S>();
  if (j.kind == JointKind::continuous) {
    q = numeric::lit<S>(numeric::to_double(geometry::math::pi<S>()) * (2 * static_cast<double>(g.uniform()) - 1));
  } else if (j.kind != JointKind::fixed) {
    const S u = numeric::lit<S>(static_cast<double>(g.uniform()));
    q = j.lower + (j.upper - j.lower) * u;
  }
  const DualQuat<S> rel = joint_pose(j, q);
  return s_is_parent ? x_s * rel : x_s * geometry::inverse(rel);
}

// The belief sampler's jitter: x moved by N(0, sigma_t^2) per axis and a rotation by
// N(0, sigma_r^2) about a random axis (geometry::perturb).
template <class S, class G>
DualQuat<S> jitter(const DualQuat<S>& x, G& g, S sigma_t, S sigma_r) {
  return geometry::perturb(x, g, sigma_t, sigma_r);
}

// Systematic (low-variance) resampling: writes out_n indices into weights[0, n), each index i
// appearing floor or ceil of out_n * w_i / sum(w) times, in increasing order. Returns false
// (and leaves `out` untouched) when the weights are not usable (none, a negative or non-finite
// one, or all zero). Draws one uniform when it returns true.
template <int MaxT, int MaxM, class S, class G>
bool resample_systematic(const S weights[], int n, int out[], int out_n, G& g) {
  const S zero = numeric::zero<S>();
  S total = zero;
  for (int i = 0; i < MaxT; ++i) {
    if (i >= n) break;
    const S w = weights[i];
    if (!(w >= zero) || !numeric::isfinite(w)) return false;
    total = total + w;
  }
  if (n <= 0 || !(total > zero) || out_n <= 0) return false;
  const S step = total / numeric::from_int<S>(out_n);
  S u = numeric::lit<S>(static_cast<double>(g.uniform())) * step, cumulative = weights[0];
  int i = 0;
  for (int k = 0; k < MaxM; ++k) {
    if (k >= out_n) break;
    for (int r = 0; r < MaxT; ++r) {  // at most n - 1 steps over the whole draw
      if (!(u > cumulative && i + 1 < n)) break;
      cumulative = cumulative + weights[++i];
    }
    out[k] = i;
    u = u + step;
  }
  return true;
}

}  // namespace nbp
}  // namespace mcpl
