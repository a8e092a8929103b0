#pragma once
// Continuous rotational symmetry of a part mesh: is the part (within a tolerance) a body of
// revolution, and about which axis?
//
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
};

// The symmetry axis of mesh, or none. When several candidates pass (a sphere), the one with the
// smallest deviation. std::invalid_argument for an empty mesh.
std::optional<SymmetryAxis> detect_symmetry_axis(const model::Mesh& mesh, const SymmetryOptions& options = {});

// The same from a prepared surface (samples, moments and index of the same mesh); what
// make_part_model_info uses so that the mesh is sampled and indexed once.
std::optional<SymmetryAxis> detect_symmetry_axis(const SurfaceIndex& surface, const SurfaceMoments& moments,
                                                 const std::vector<Eigen::Vector3d>& samples,
                                                 const SymmetryOptions& options = {});

// d(θ) above for one axis (direction need not be unit) through point, by angle (radians).
double rotation_deviation(const SurfaceIndex& surface, const std::vector<Eigen::Vector3d>& samples,
                          const Eigen::Vector3d& direction, const Eigen::Vector3d& point, double angle);

}  // namespace mcpl::metrics
