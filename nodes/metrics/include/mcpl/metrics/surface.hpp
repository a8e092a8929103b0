#pragma once
// The surface of a part mesh as the metrics see it: deterministic area-weighted samples, the
// area moments (area, centroid, covariance), and exact point-to-surface distances through a
// uniform grid of the triangles.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/model/mesh.hpp"

namespace mcpl::metrics {

inline constexpr std::uint64_t kDefaultSeed = 0x6d63706c;  // "mcpl"

// count points on the surface, area-weighted and stratified: point i falls at the cumulative
// area (i + u_i) / count of the triangles in mesh order, uniformly inside its triangle; the points are
// then shuffled, so that any prefix is spread over the whole surface (early exits stay
// representative). The random numbers come from a fixed generator (splitmix64), so the samples are the same on every
// platform and run for the same mesh, count and seed. Empty for an empty (or zero-area) mesh.
std::vector<Eigen::Vector3d> sample_surface(const model::Mesh& mesh, std::size_t count,
                                            std::uint64_t seed = kDefaultSeed);

struct SurfaceMoments {
  double area = 0;                                          // m^2
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();       // area-weighted mean of the surface
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();     // area-weighted, about the centroid
};
// Exact (per-triangle closed form), not from samples.
SurfaceMoments surface_moments(const model::Mesh& mesh);

// Closest points on a mesh's triangles. The triangles are binned into cubic cells of a uniform
// grid over their bounds (about one cell per triangle); a query searches shells of cells around
// the point's cell, from the first that can hold a triangle (a precomputed Chebyshev distance
// to the nearest non-empty cell), until no nearer triangle can remain, so the answer is exact (the true
// closest point of the triangle soup) for points inside or outside the grid.
// Immutable after construction: concurrent queries are safe.
class SurfaceIndex {
 public:
  explicit SurfaceIndex(const model::Mesh& mesh);   // std::invalid_argument for an empty mesh

  double distance(const Eigen::Vector3d& p) const { return std::sqrt(squared_distance(p)); }
  double squared_distance(const Eigen::Vector3d& p) const;
  // min(distance(p), cap): the search stops once no triangle nearer than cap can remain, which
  // makes far points cheap when only "at least cap" matters.
  double distance(const Eigen::Vector3d& p, double cap) const;
  Eigen::Vector3d closest_point(const Eigen::Vector3d& p) const;

  std::size_t triangle_count() const noexcept { return a_.size(); }
  const Eigen::AlignedBox3d& bounds() const noexcept { return box_; }
  Eigen::Vector3i grid_size() const noexcept { return dims_; }

 private:
  double search(const Eigen::Vector3d& p, Eigen::Vector3d* closest, double cap2) const;

  std::vector<Eigen::Vector3d> a_, b_, c_;   // triangle corners
  Eigen::AlignedBox3d box_;                  // the grid's extent (triangle bounds, padded)
  double cell_ = 0;                          // cell edge length
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> offsets_;       // per cell, into items_ (CSR)
  std::vector<std::uint32_t> items_;         // triangle indices
  std::vector<std::uint16_t> empty_radius_;  // per cell: Chebyshev distance to a non-empty cell
};

}  // namespace mcpl::metrics
