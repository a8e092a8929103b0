// The fused-loop estimator: Algorithms 1-3 as plain loops over the same kernels the graph's
// processes call, parallel over (stream, particle) with oneTBB. No channels, no processes. It
// is the formats' loop (numeric.cpp) in double: one loop, whatever the number type.
#include <algorithm>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/pose/estimator.hpp"
#include "mcpl/pose/numeric.hpp"

namespace mcpl::pose {

EstimateResult estimate_fused(const Problem& p, int threads, const Progress& progress, const IterationTap& tap) {
  return estimate_numeric(p, Numeric::double_, threads, progress, tap);
}

std::vector<Eigen::Isometry3d> part_poses(const Problem& p, const std::vector<Particle>& estimates) {
  std::vector<Eigen::Isometry3d> out;
  for (const PartMap& pm : p.parts) out.push_back(geometry::to_isometry(estimates[pm.node]) * pm.node_T_part);
  return out;
}

double steady_ms(const std::vector<double>& ms) {
  if (ms.empty()) return 0.0;
  const std::size_t from = ms.size() < 4 ? 0 : 1, to = ms.size() < 4 ? ms.size() : ms.size() - 1;
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += ms[i];
  return s / static_cast<double>(to - from);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

}  // namespace mcpl::pose
