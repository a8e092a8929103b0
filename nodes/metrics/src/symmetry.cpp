// Continuous rotational symmetry: candidate axes, each tested by rotations by golden-angle
// multiples against the exact surface.
#include "mcpl/metrics/symmetry.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace mcpl::metrics {

namespace {

Eigen::Isometry3d rotation_about(const Eigen::Vector3d& unit, const Eigen::Vector3d& point, double angle) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::AngleAxisd(angle, unit).toRotationMatrix();
  m.translation() = point - m.linear() * point;
  return m;
}

// d(angle) = (mean_s dist(R s, M) + mean_s dist(R^-1 s, M)) / 2, exact, except that it gives up
// (returning a value above limit) as soon as the running sum shows d > limit. Both directions
// are summed together so that a failing axis is rejected after few samples. Distances are first
// taken capped at 4 * limit (cheap for points far from the surface: the search stops at the
// cap); a capped sum above the budget rejects exactly, and only the capped points are measured
// in full afterwards.
double deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d& unit,
                 const Eigen::Vector3d& point, double angle, double limit) {
  const Eigen::Isometry3d forward = rotation_about(unit, point, angle);
  const Eigen::Isometry3d backward = rotation_about(unit, point, -angle);
  const double n2 = 2 * static_cast<double>(samples.size());
  const double budget = limit * n2;
  const double cap = std::isfinite(limit) ? 4 * limit : std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> capped;
  double sum = 0;
  for (const auto& s : samples) {
    const Eigen::Vector3d moved[2] = {forward * s, backward * s};
    for (const auto& p : moved) {
      const double d = surface.distance(p, cap);
      if (d >= cap) capped.push_back(p);
      sum += d;
    }
    if (sum > budget) return sum / n2;
  }
  for (const auto& p : capped) {
    sum += surface.distance(p) - cap;
    if (sum > budget) return sum / n2;
  }
  return sum / n2;
}

Eigen::Vector3d canonical_sign(Eigen::Vector3d v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v(k) < 0 ? Eigen::Vector3d(-v) : v;
}

}  // namespace

double rotation_deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples,
                          const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double angle) {
  if (samples.empty()) return 0;
  return deviation(surface, samples, direction.normalized(), point, angle, std::numeric_limits<double>::infinity());
}

std::optional<SymmetryAxis> detect_symmetry_axis(const SurfaceIndex& surface, const SurfaceMoments& moments,
                                                 const std::vector<Eigen::Vector3d>& samples,
                                                 const SymmetryOptions& options) {
  if (samples.empty() || !(moments.area > 0)) return std::nullopt;
  // Candidates: the principal axes of the surface, then the frame's axes unless one of the
  // principal axes is already within half a degree of them.
  std::vector<Eigen::Vector3d> candidates;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moments.covariance);
  for (int k = 0; k < 3; ++k) candidates.push_back(eig.eigenvectors().col(k).normalized());
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    bool duplicate = false;
    for (const auto& c : candidates) duplicate = duplicate || std::abs(c.dot(e)) > std::cos(0.5 * std::numbers::pi / 180);
    if (!duplicate) candidates.push_back(e);
  }

  constexpr double golden = std::numbers::pi * (3 - 2.23606797749978969640);  // 137.508 degrees
  const Eigen::Vector3d& point = moments.centroid;
  std::optional<SymmetryAxis> best;
  for (const auto& axis : candidates) {
    double r2 = 0;
    for (const auto& s : samples) {
      const Eigen::Vector3d d = s - point;
      r2 += (d - d.dot(axis) * axis).squaredNorm();
    }
    const double r_rms = std::sqrt(r2 / static_cast<double>(samples.size()));
    if (!(r_rms > 0)) continue;  // all on a line: no rotation about it is visible
    const double tolerance = options.relative_tolerance * r_rms;
    double worst = 0;
    for (int k = 1; k <= options.angles && worst <= tolerance; ++k)
      worst = std::max(worst, deviation(surface, samples, axis, point, k * golden, tolerance));
    if (worst <= tolerance && (!best || worst / tolerance < best->deviation / best->tolerance))
      best = SymmetryAxis{canonical_sign(axis), point, worst, tolerance};
  }
  return best;
}

std::optional<SymmetryAxis> detect_symmetry_axis(const model::Mesh& mesh, const SymmetryOptions& options) {
  const SurfaceIndex surface(mesh);
  return detect_symmetry_axis(surface, surface_moments(mesh), sample_surface(mesh, options.samples, options.seed),
                              options);
}

}  // namespace mcpl::metrics
