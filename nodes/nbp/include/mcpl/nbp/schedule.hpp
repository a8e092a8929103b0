#pragma once
// The annealing schedule of the belief sampler, on the host: the kernels (sampling.hpp) take
// the iteration's sigmas and reinit share as numbers, computed here once per iteration.
#include <algorithm>
#include <cmath>

#include "mcpl/nbp/sampling.hpp"

namespace mcpl::nbp {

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

// The jitter of iteration n of the schedule.
template <class S, class G>
DualQuat<S> jitter(const DualQuat<S>& x, G& g, const JitterSchedule& s, int iteration) {
  return jitter(x, g, static_cast<S>(s.translation(iteration)), static_cast<S>(s.rotation(iteration)));
}

}  // namespace mcpl::nbp
