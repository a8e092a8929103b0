#pragma once
// Rotational symmetry of a part mesh: is the part (within a tolerance) a body of revolution, and
// about which axis (detect_symmetry_axis)? Which discrete turns map it onto itself, as a group
// (detect_symmetry_group)?
//
// Continuous axis:
// Candidate axes are the principal axes of the area-weighted surface (a body of revolution's
// axis is always one of them) and the part frame's x, y and z axes (which a generator or CAD
// tool usually aligns with the axis, and which still work when the surface's second moments are
// isotropic and the principal axes are arbitrary), all through the surface centroid (which lies
// on every symmetry axis). A candidate is a symmetry axis when, for each of `angles` rotations
// about it by multiples of the golden angle (137.5°, 275.0°, 52.5°, 190.0°, ...: never close to a
// multiple of 360°/n for all of them at once, so that a part with only a discrete n-fold
// symmetry — a square or hexagonal bar, a 32-faceted cylinder seen at its facet angles — is not
// taken for continuous by luck of the angles), the symmetric mean closest-point distance
//   d(θ) = ½ (mean_s dist(R_θ s, M) + mean_s dist(R_-θ s, M))
// between the sampled surface points s, rotated, and the mesh surface M is at most
//   tolerance = relative_tolerance * r_rms,
// r_rms being the RMS distance of the samples from the candidate axis: the scale at which a
// rotation about that axis becomes visible (see docs/metrics.md for why not the bounding-box
// diagonal). Distances are exact point-to-triangle distances, so sampling density does not
// enter the deviation.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/metrics/surface.hpp"
#include "mcpl/model/mesh.hpp"

namespace mcpl::metrics {

struct SymmetryAxis {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, part frame; sign: largest |component| positive
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // a point on the axis (the surface centroid), part frame, m
  double deviation = 0;   // the largest d(θ) over the tested angles, m
  double tolerance = 0;   // the tolerance it was compared with, m
};

struct SymmetryOptions {
  std::size_t samples = 1500;        // surface samples used for the test
  std::uint64_t seed = kDefaultSeed;
  int angles = 7;                    // non-trivial rotations tested per candidate axis
  double relative_tolerance = 0.10;  // of the RMS radius about the candidate axis (docs/metrics.md)
  // Discrete turns (detect_symmetry_group): the same deviation d(360°/n) against
  // discrete_relative_tolerance times the RMS radius about the turn's axis.
  bool discrete = true;                       // false: the group is the identity (and the continuous axis)
  double discrete_relative_tolerance = 0.10;  // of the RMS radius about the turn's axis, for the mean d
  double discrete_max_relative_tolerance = 0.005;  // of the bounding-box diagonal, for the largest distance
};

// The symmetry axis of mesh, or none. When several candidates pass (a sphere), the one with the
// smallest deviation. std::invalid_argument for an empty mesh.
std::optional<SymmetryAxis> detect_symmetry_axis(const model::Mesh& mesh, const SymmetryOptions& options = {});

// The same from a prepared surface (samples, moments and index of the same mesh); what
// make_part_model_info uses so that the mesh is sampled and indexed once.
std::optional<SymmetryAxis> detect_symmetry_axis(const SurfaceIndex& surface, const SurfaceMoments& moments,
                                                 const std::vector<Eigen::Vector3d>& samples,
                                                 const SymmetryOptions& options = {});

// Discrete rotational symmetry (as the BOP benchmark's "symmetries_discrete"): the proper
// rotations S about axes through the surface centroid c that map the surface onto itself.
//
// Candidates: n-fold turns, n = 2, 3, 4, 6 (4 only when 2 passed, 6 only when 2 and 3 passed),
// about the frame's x, y, z and the surface's principal axes (those not within 0.5° of an
// earlier candidate), through c. A turn passes when both
//   - d(360°/n) (rotation_deviation, the same symmetric mean closest-point distance as for the
//     continuous axis) is at most discrete_relative_tolerance * r_rms, r_rms the RMS distance of
//     the samples from the turn's axis (the scale of the turn's motion: a point moves by
//     2 r sin(180°/n)), and
//   - the largest distance of a turned sample from the surface (rotation_max_deviation) is at
//     most discrete_max_relative_tolerance * the bounding-box diagonal.
// The mean alone does not do for discrete turns: a half turn end over end moves the whole part
// by its length but changes only the ends, a small share of the area. The screwdriver tip turned
// end over end (its blade onto the other, hexagonal, end) has a mean deviation of 0.16 mm,
// 0.005 r_rms, but a largest one of 4.0 mm; the tolerances are set from the measured ratios of
// the shipped parts (docs/metrics.md).
// Each axis contributes its highest passing n as a generator; generators are added in order of
// increasing d / tolerance, each with the closure of the group under composition (products of
// two half turns about perpendicular axes are the half turn about the third), and a generator
// whose closure is not a finite group of distinct turns (an element within 50° of another,
// which a 2-, 3-, 4- or 6-fold group never has, or more than 60 elements) is dropped: two
// near-duplicate axes cannot make the group blow up.
//
// A body of revolution (a continuous axis a) keeps a: the only discrete turns tested are half
// turns about one axis perpendicular to a (the frame axis most perpendicular to a, made
// perpendicular; for a body of revolution every perpendicular axis is equivalent), which a
// plain cylinder has and a screwdriver does not. Its group is then {I} or {I, F}.
struct DiscreteTurn {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, part frame, through SymmetryGroup::point; canonical sign
  int order = 2;          // n: a turn by 360°/n
  double deviation = 0;       // d(360°/n), m; once above tolerance a lower bound (the sum stops early); NaN when
                              // not measured (max_deviation failed first)
  double tolerance = 0;       // discrete_relative_tolerance * r_rms about the axis, m
  double max_deviation = 0;   // rotation_max_deviation, m; once above max_tolerance a lower bound
  double max_tolerance = 0;   // discrete_max_relative_tolerance * the bounding-box diagonal, m
  bool accepted = false;      // both within their tolerances
};

struct SymmetryGroup {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the surface centroid: every rotation is about it, part frame, m
  std::optional<SymmetryAxis> axis;                  // the continuous axis, if any (detect_symmetry_axis)
  // The discrete group, part frame, rotations about point; the identity first, then in the order
  // found; closed under composition (to 1e-6). A part point x maps to point + S (x - point).
  std::vector<Eigen::Matrix3d> rotations{Eigen::Matrix3d::Identity()};
  std::vector<DiscreteTurn> tested;                  // every candidate turn, in test order
  std::string description;                           // describe_symmetry(rotations, axis)
};

// std::invalid_argument for an empty mesh.
SymmetryGroup detect_symmetry_group(const model::Mesh& mesh, const SymmetryOptions& options = {});
SymmetryGroup detect_symmetry_group(const SurfaceIndex& surface, const SurfaceMoments& moments,
                                    const std::vector<Eigen::Vector3d>& samples, const SymmetryOptions& options = {});

// A short name of the group for reports: "none", "C2 about x", "D2 (C2 about x, y, z)",
// "D4 (C4 about x)", "O (cube, 24)", "continuous about x", "continuous about x, C2 about y".
// An axis within 1° of a frame axis is named by it, others by their components.
std::string describe_symmetry(const std::vector<Eigen::Matrix3d>& rotations, const std::optional<SymmetryAxis>& axis = {});

// The axis (unit, canonical sign) and angle (radians, in [0, pi]) of a rotation; the axis is x
// for the identity.
std::pair<Eigen::Vector3d, double> rotation_axis_angle(const Eigen::Matrix3d& rotation);

// The largest distance from a rotated sample to the surface, over the rotations by ±angle:
// max_s dist(R_±θ s, M), a one-sided Hausdorff distance of the turned samples (see
// detect_symmetry_group for why the mean d(θ) alone does not do for discrete turns).
double rotation_max_deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples,
                              const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double angle);

// d(θ) above for one axis (direction need not be unit) through point, by angle (radians).
double rotation_deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples,
                          const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double angle);

}  // namespace mcpl::metrics
