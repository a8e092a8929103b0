// What the first seed paper claims of a design's critical path, for `mcpl profile` to check.
#include "mcpl/pose/estimator.hpp"

namespace mcpl::pose {

std::optional<BottleneckClaim> critical_path_claim(const Problem& p) {
  if (p.design.synth.algorithm != Algorithm::nbp) return std::nullopt;
  return BottleneckClaim{"raster_core", "the first paper, Section 5.2: the raster cores are the critical path of NBP"};
}

}  // namespace mcpl::pose
