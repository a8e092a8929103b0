#pragma once
// The samplers of PMPNBP (the first paper's Algorithms 1-2) as kernels: the pairwise sampler
// (a pose of t compatible with a pose of s under the joint), the belief sampler's jitter with
// its annealed schedule, and the resampler (importance resampling of T weighted particles down
// to M). Engines are anything with `double uniform()` and `double normal()` (mcpl::Rng).
#include <cmath>
#include <cstddef>
#include <algorithm>
#include <span>

#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/pairwise.hpp"

namespace mcpl::nbp {

// A compatible pose for the other end of the joint: the joint value uniform in its range
// (a full turn for a continuous joint). s_is_parent: the given pose is the joint's parent.
template <class S, class G>
DualQuat<S> pairwise_sample(const JointModel<S>& j, const DualQuat<S>& x_s, bool s_is_parent, G& g) {
  S q = S(0);
  if (j.kind == JointKind::continuous) q = static_cast<S>(geometry::math::Traits<S>::to_double(geometry::math::pi<S>()) * (2 * g.uniform() - 1));
  else if (j.kind != JointKind::fixed) q = j.lower + (j.upper - j.lower) * static_cast<S>(g.uniform());
  const DualQuat<S> rel = joint_pose(j, q);
  return s_is_parent ? x_s * rel : x_s * geometry::inverse(rel);
}

// The jitter of iteration n: sigma_n = max(floor, sigma_0 * decay^n), for translation (m) and
// rotation (rad) alike.
// The belief sampler also draws a share of its particles afresh from the initialisation's
// proposal (the segmentation), annealed alike: reinit_n = max(reinit_floor, reinit0 * decay^n).
// It keeps hypotheses alive that resampling would lose for good — the other end of a bar that
// looks the same both ways round, until the parts attached to it have been found.
struct JitterSchedule {
  double translation0 = 0.02, rotation0 = 0.2;
  double decay = 0.95;
  double translation_floor = 0.002, rotation_floor = 0.02;
  double reinit0 = 0.2, reinit_floor = 0.02;
  double translation(int n) const { return std::max(translation_floor, translation0 * std::pow(decay, n)); }
  double rotation(int n) const { return std::max(rotation_floor, rotation0 * std::pow(decay, n)); }
  double reinit(int n) const { return std::max(reinit_floor, reinit0 * std::pow(decay, n)); }
};

template <class S, class G>
DualQuat<S> jitter(const DualQuat<S>& x, G& g, const JitterSchedule& s, int iteration) {
  return geometry::perturb(x, g, static_cast<S>(s.translation(iteration)), static_cast<S>(s.rotation(iteration)));
}

// Systematic (low-variance) resampling: writes out.size() indices into `weights`, each index i
// appearing floor or ceil of out.size() * w_i / sum(w) times, in increasing order. Returns false
// (and leaves `out` untouched) when the weights are not usable (empty, a negative or non-finite
// one, or all zero).
template <class G>
bool resample_systematic(std::span<const double> weights, std::span<std::size_t> out, G& g) {
  double total = 0;
  for (double w : weights) {
    if (!(w >= 0) || !std::isfinite(w)) return false;
    total += w;
  }
  if (weights.empty() || !(total > 0) || out.empty()) return false;
  const double step = total / static_cast<double>(out.size());
  double u = g.uniform() * step, cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < out.size(); ++k, u += step) {
    while (u > cumulative && i + 1 < weights.size()) cumulative += weights[++i];
    out[k] = i;
  }
  return true;
}

}  // namespace mcpl::nbp
