// Surface samples, moments and the closest-point grid against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mcpl/metrics/surface.hpp"
#include "test_util.hpp"

namespace mcpl::metrics {
namespace {

// The exact distance by testing every triangle: the reference for the grid.
double brute_force(const model::Mesh& mesh, const Eigen::Vector3d& p) {
  model::Mesh one;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    one.vertices = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    one.triangles = {{0, 1, 2}};
    if ((one.vertices[1] - one.vertices[0]).cross(one.vertices[2] - one.vertices[0]).squaredNorm() == 0) continue;
    best = std::min(best, SurfaceIndex(one).distance(p));
  }
  return best;
}

TEST(Surface, SamplesAreDeterministicOnTheSurfaceAndAreaWeighted) {
  const model::Mesh box = model::make_box({0.2, 0.1, 0.05});
  const auto a = sample_surface(box, 2000);
  const auto b = sample_surface(box, 2000);
  ASSERT_EQ(a.size(), 2000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, sample_surface(box, 2000, 7));  // another seed, other points
  const SurfaceIndex index(box);
  std::size_t on_top_or_bottom = 0;
  for (const auto& p : a) {
    EXPECT_LT(index.distance(p), 1e-9);
    on_top_or_bottom += std::abs(std::abs(p.z()) - 0.025) < 1e-9;
  }
  // The +-z faces hold 2 * 0.02 / (2 * (0.02 + 0.01 + 0.005)) = 4/7 of the area; stratified
  // sampling puts the share within a few points of it.
  EXPECT_NEAR(static_cast<double>(on_top_or_bottom) / 2000, 4.0 / 7, 0.003);
  EXPECT_TRUE(sample_surface(model::Mesh{}, 100).empty());
}

TEST(Surface, MomentsOfABox) {
  model::Mesh box = model::make_box({0.2, 0.1, 0.05});
  box.transform(Eigen::Isometry3d(Eigen::Translation3d(0.1, -0.2, 0.3)));
  const SurfaceMoments m = surface_moments(box);
  EXPECT_NEAR(m.area, 2 * (0.02 + 0.01 + 0.005), 1e-7);  // float vertices
  EXPECT_NEAR((m.centroid - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 0, 1e-7);
  EXPECT_NEAR(m.covariance(0, 1), 0, 1e-9);
  EXPECT_GT(m.covariance(0, 0), m.covariance(1, 1));
  EXPECT_GT(m.covariance(1, 1), m.covariance(2, 2));
}

TEST(Surface, GridDistancesEqualBruteForceNearAndFar) {
  const model::Mesh& mesh = test::tool("clamp").part("clamp_handle").mesh;
  const SurfaceIndex index(mesh);
  EXPECT_EQ(index.triangle_count(), mesh.triangle_count());
  const auto near = sample_surface(mesh, 40, 3);
  const Eigen::Vector3d c = index.bounds().center();
  int checked = 0;
  for (std::size_t i = 0; i < near.size(); ++i) {
    // On the surface, just off it, inside the bounds, outside them, and a metre away.
    const Eigen::Vector3d dir = Eigen::Vector3d(std::sin(3.0 * i), std::cos(5.0 * i), std::sin(7.0 * i + 1)).normalized();
    const Eigen::Vector3d points[] = {near[i], near[i] + 0.004 * dir, c + 0.03 * dir, c + 0.12 * dir, c + 1.0 * dir};
    for (const auto& p : points) {
      const double expected = brute_force(mesh, p);
      EXPECT_NEAR(index.distance(p), expected, 1e-12) << p.transpose();
      EXPECT_NEAR((index.closest_point(p) - p).norm(), expected, 1e-12);
      EXPECT_NEAR(index.distance(p, 0.01), std::min(expected, 0.01), 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 200);
  EXPECT_TRUE(std::isnan(index.distance(Eigen::Vector3d(std::nan(""), 0, 0))));
}

TEST(Surface, EmptyMeshIsRejected) { EXPECT_THROW(SurfaceIndex(model::Mesh{}), std::invalid_argument); }

}  // namespace
}  // namespace mcpl::metrics
