#pragma once
// The random stream of one draw site: (what, node or stream, iteration, particle). Every
// estimator, and the lowered design, draws from these, so the numbers do not depend on who
// draws them or in what order. C++14, as the HLS front end reads it.
#include <stdint.h>

#include "mcpl/runtime/rng.hpp"

namespace mcpl {
namespace pose {

enum class Draw : uint64_t { init = 1, belief_sampler = 2, pairwise_sampler = 3, resampler = 4 };

inline Rng particle_rng(uint64_t seed, Draw what, uint64_t where, int iteration, uint64_t particle) {
  uint64_t k = mix_keys(seed, static_cast<uint64_t>(what));
  k = mix_keys(k, where);
  k = mix_keys(k, static_cast<uint64_t>(iteration));
  return Rng(mix_keys(k, particle));
}

}  // namespace pose
}  // namespace mcpl
