// Rotational symmetry: continuous axes (candidate axes, each tested by rotations by golden-angle
// multiples against the exact surface) and the discrete group (n-fold turns about candidate
// axes, closed under composition).
#include "mcpl/metrics/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  // A half turn is its own inverse: both directions are the same points, measured once.
  const bool half_turn = std::abs(std::abs(angle) - std::numbers::pi) < 1e-12;
  const double n2 = 2 * static_cast<double>(samples.size());
  const double budget = limit * n2;
  const double cap = std::isfinite(limit) ? 4 * limit : std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> capped;
  double sum = 0;
  for (const auto& s : samples) {
    const Eigen::Vector3d moved[2] = {forward * s, backward * s};
    for (int k = 0; k < (half_turn ? 1 : 2); ++k) {
      const double d = surface.distance(moved[k], cap);
      if (d >= cap) capped.push_back(moved[k]);
      sum += half_turn ? 2 * d : d;
    }
    if (sum > budget) return sum / n2;
  }
  for (const auto& p : capped) {
    sum += (half_turn ? 2 : 1) * (surface.distance(p) - cap);
    if (sum > budget) return sum / n2;
  }
  return sum / n2;
}

// max_s dist(R s, M) over both directions, giving up (returning a value above limit) at the
// first sample farther than limit: a failing turn is rejected after few samples.
double max_deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d& unit,
                     const Eigen::Vector3d& point, double angle, double limit) {
  const Eigen::Isometry3d forward = rotation_about(unit, point, angle);
  const Eigen::Isometry3d backward = rotation_about(unit, point, -angle);
  const bool half_turn = std::abs(std::abs(angle) - std::numbers::pi) < 1e-12;
  const double cap = std::isfinite(limit) ? 1.01 * limit : std::numeric_limits<double>::infinity();
  double worst = 0;
  for (const auto& s : samples) {
    worst = std::max(worst, surface.distance(forward * s, cap));
    if (!half_turn) worst = std::max(worst, surface.distance(backward * s, cap));
    if (worst > limit) return worst;
  }
  return worst;
}

Eigen::Vector3d canonical_sign(Eigen::Vector3d v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v(k) < 0 ? Eigen::Vector3d(-v) : v;
}

double rms_radius(const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d& point, const Eigen::Vector3d& unit) {
  double r2 = 0;
  for (const auto& s : samples) {
    const Eigen::Vector3d d = s - point;
    r2 += (d - d.dot(unit) * unit).squaredNorm();
  }
  return std::sqrt(r2 / static_cast<double>(samples.size()));
}

double angle_of(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

constexpr double kDegree = std::numbers::pi / 180;
constexpr double kSameElement = 0.5 * kDegree;   // products equal to an element within this are that element
constexpr double kMinSeparation = 50 * kDegree;  // distinct elements of a 2/3/4/6-fold group differ by >= 60°
constexpr std::size_t kMaxGroup = 60;

// The closure of group (closed) with generator g, or nothing when it is not a finite group of
// well-separated turns.
std::optional<std::vector<Eigen::Matrix3d>> closure(std::vector<Eigen::Matrix3d> group, const Eigen::Matrix3d& g) {
  group.push_back(g);
  for (bool grew = true; grew;) {
    grew = false;
    const std::size_t n = group.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Matrix3d p = group[i] * group[j];
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto& e : group) nearest = std::min(nearest, angle_of(e.transpose() * p));
        if (nearest <= kSameElement) continue;
        if (nearest < kMinSeparation || group.size() >= kMaxGroup) return std::nullopt;
        // Re-orthonormalised, so that long products do not drift.
        group.push_back(Eigen::Quaterniond(p).normalized().toRotationMatrix());
        grew = true;
      }
  }
  return group;
}

std::string axis_name(const Eigen::Vector3d& a) {
  static const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (std::abs(a(k)) > std::cos(kDegree)) return names[k];
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", a.x(), a.y(), a.z());
  return buf;
}

}  // namespace

std::pair<Eigen::Vector3d, double> rotation_axis_angle(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  if (!(n > 0)) return {Eigen::Vector3d::UnitX(), 0.0};
  return {canonical_sign(q.vec() / n), 2 * std::atan2(n, q.w())};
}

std::string describe_symmetry(const std::vector<Eigen::Matrix3d>& rotations, const std::optional<SymmetryAxis>& axis) {
  // The axes of the non-identity elements, with the number of elements about each (n - 1 for
  // an n-fold axis).
  std::vector<std::pair<Eigen::Vector3d, int>> axes;
  for (const auto& r : rotations) {
    const auto [a, angle] = rotation_axis_angle(r);
    if (angle <= kSameElement) continue;
    auto it = std::find_if(axes.begin(), axes.end(), [&](const auto& e) { return std::abs(e.first.dot(a)) > std::cos(kDegree); });
    if (it == axes.end()) axes.emplace_back(a, 1);
    else ++it->second;
  }
  // Higher orders first; among equal orders by the dominant component (x, y, z), for stable names.
  const auto dominant = [](const Eigen::Vector3d& a) {
    Eigen::Index k = 0;
    a.cwiseAbs().maxCoeff(&k);
    return k;
  };
  std::stable_sort(axes.begin(), axes.end(), [&](const auto& l, const auto& r) {
    return l.second != r.second ? l.second > r.second : dominant(l.first) < dominant(r.first);
  });
  // Built with append: GCC 12 warns (-Wrestrict, a false positive) on some string operator+ chains.
  std::string s;
  const auto cyclic = [&s](int order, const Eigen::Vector3d& a) {
    s.append("C").append(std::to_string(order)).append(" about ").append(axis_name(a));
  };
  if (axis) {
    s.append("continuous about ").append(axis_name(axis->direction));
    for (const auto& [a, count] : axes) {
      s.append(", ");
      cyclic(count + 1, a);
    }
    return s;
  }
  const std::size_t n = rotations.size();
  if (axes.empty()) return "none";
  if (axes.size() == 1) {
    cyclic(axes[0].second + 1, axes[0].first);
    return s;
  }
  if (n == 12) return "T (tetrahedral, 12)";
  if (n == 24) return "O (cube, 24)";
  if (n == 60) return "I (icosahedral, 60)";
  const int m = axes[0].second + 1;  // dihedral: the main axis, and m half turns perpendicular to it
  s.append("D").append(std::to_string(m)).append(" (");
  if (m == 2) {
    s.append("C2 about ");
    for (std::size_t k = 0; k < axes.size(); ++k) s.append(k ? ", " : "").append(axis_name(axes[k].first));
  } else {
    cyclic(m, axes[0].first);
    s.append(", ").append(std::to_string(axes.size() - 1)).append(" C2 perpendicular");
  }
  return s.append(")");
}

double rotation_max_deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples,
                              const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double angle) {
  if (samples.empty()) return 0;
  return max_deviation(surface, samples, direction.normalized(), point, angle, std::numeric_limits<double>::infinity());
}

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
    const double r_rms = rms_radius(samples, point, axis);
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

SymmetryGroup detect_symmetry_group(const SurfaceIndex& surface, const SurfaceMoments& moments,
                                    const std::vector<Eigen::Vector3d>& samples, const SymmetryOptions& options) {
  SymmetryGroup group;
  group.point = moments.centroid;
  if (samples.empty() || !(moments.area > 0)) {
    group.description = describe_symmetry(group.rotations);
    return group;
  }
  group.axis = detect_symmetry_axis(surface, moments, samples, options);
  const Eigen::Vector3d& point = group.point;

  // Candidate turns: (axis, n).
  std::vector<Eigen::Vector3d> axes;
  const auto add_axis = [&](const Eigen::Vector3d& a) {
    for (const auto& c : axes)
      if (std::abs(c.dot(a)) > std::cos(0.5 * kDegree)) return;
    axes.push_back(canonical_sign(a.normalized()));
  };
  if (group.axis) {
    // One half turn perpendicular to the continuous axis: about the frame axis most
    // perpendicular to it, made perpendicular.
    const Eigen::Vector3d& a = group.axis->direction;
    int k = 0;
    for (int j = 1; j < 3; ++j)
      if (std::abs(a(j)) < std::abs(a(k))) k = j;
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    add_axis(e - e.dot(a) * a);
  } else {
    for (int k = 0; k < 3; ++k) add_axis(Eigen::Vector3d::Unit(k));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moments.covariance);
    for (int k = 2; k >= 0; --k) add_axis(eig.eigenvectors().col(k));  // largest extent first
  }

  struct Generator {
    Eigen::Matrix3d rotation;
    double ratio;
  };
  std::vector<Generator> generators;
  const double max_tolerance = options.discrete_max_relative_tolerance * surface.bounds().diagonal().norm();
  if (options.discrete) {
    for (const auto& a : axes) {
      const double r_rms = rms_radius(samples, point, a);
      if (!(r_rms > 0)) continue;  // all on the axis: no turn about it is visible
      const double tolerance = options.discrete_relative_tolerance * r_rms;
      const auto test = [&](int n) {
        // The maximum first: it rejects at the first sample beyond its tolerance.
        DiscreteTurn t{a, n, 0, tolerance, 0, max_tolerance, false};
        t.max_deviation = max_deviation(surface, samples, a, point, 2 * std::numbers::pi / n, max_tolerance);
        if (t.max_deviation <= max_tolerance) t.deviation = deviation(surface, samples, a, point, 2 * std::numbers::pi / n, tolerance);
        else t.deviation = std::numeric_limits<double>::quiet_NaN();  // not measured
        t.accepted = t.max_deviation <= max_tolerance && t.deviation <= tolerance;
        group.tested.push_back(t);
        return t;
      };
      const DiscreteTurn two = test(2);
      const DiscreteTurn three = group.axis ? DiscreteTurn{} : test(3);
      std::optional<DiscreteTurn> best;
      if (two.accepted) best = two;
      if (three.accepted) best = three;
      if (two.accepted && !group.axis) {
        const DiscreteTurn four = test(4);
        if (four.accepted) best = four;
        if (three.accepted) {
          const DiscreteTurn six = test(6);
          if (six.accepted) best = six;
        }
      }
      if (best)
        generators.push_back({Eigen::AngleAxisd(2 * std::numbers::pi / best->order, a).toRotationMatrix(),
                              std::max(best->deviation / best->tolerance, best->max_deviation / best->max_tolerance)});
    }
  }
  std::stable_sort(generators.begin(), generators.end(), [](const Generator& l, const Generator& r) { return l.ratio < r.ratio; });
  for (const auto& g : generators) {
    bool present = false;
    for (const auto& e : group.rotations) present = present || angle_of(e.transpose() * g.rotation) <= kSameElement;
    if (present) continue;
    if (auto closed = closure(group.rotations, g.rotation)) group.rotations = std::move(*closed);
  }
  group.description = describe_symmetry(group.rotations, group.axis);
  return group;
}

SymmetryGroup detect_symmetry_group(const model::Mesh& mesh, const SymmetryOptions& options) {
  const SurfaceIndex surface(mesh);
  return detect_symmetry_group(surface, surface_moments(mesh), sample_surface(mesh, options.samples, options.seed), options);
}

std::optional<SymmetryAxis> detect_symmetry_axis(const model::Mesh& mesh, const SymmetryOptions& options) {
  const SurfaceIndex surface(mesh);
  return detect_symmetry_axis(surface, surface_moments(mesh), sample_surface(mesh, options.samples, options.seed),
                              options);
}

}  // namespace mcpl::metrics
