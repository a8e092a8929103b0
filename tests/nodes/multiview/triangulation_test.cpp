// Triangulation: exact on exact views, within a millimetre or two at a pixel of noise, an
// outlier camera left out by RANSAC, a joint seen once reported missing; and the seed's method
// as its code ran (no undistortion, linear only) measurably worse on the same views.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "mcpl/multiview/reconstruction.hpp"
#include "rig.hpp"

namespace mcpl::multiview {
namespace {

std::vector<Observation> views_of(const std::vector<Camera>& cams, const Eigen::Vector3d& x, double noise, std::mt19937_64& rng, double confidence = 0.9) {
  std::normal_distribution<double> n(0, noise);
  std::vector<Observation> obs;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    const auto px = cams[c].project(x);
    if (!px) continue;
    obs.push_back({static_cast<int>(c), {*px + Eigen::Vector2d(n(rng), n(rng)), confidence}});
  }
  return obs;
}

TEST(MultiviewTriangulation, ExactViewsGiveThePointAndNoiseStaysSmall) {
  const std::vector<Camera> cams = test::ring(6);
  std::mt19937_64 rng(3);
  const Eigen::Vector3d x(150, -300, 1200);
  const JointResult exact = triangulate_joint(cams, views_of(cams, x, 0, rng));
  ASSERT_TRUE(exact.found);
  EXPECT_LT((exact.point - x).norm(), 1e-6);
  EXPECT_EQ(exact.cameras.size(), 6u);
  EXPECT_LT(exact.reprojection_px, 1e-6);
  // Six cameras around the point fix it to about a millimetre per pixel; two neighbours of a
  // ring of twelve, 30 degrees apart, fix its depth several times worse.
  EXPECT_LT(exact.mm_per_px, 1.5);
  const std::vector<Camera> twelve = test::ring(12);
  std::vector<Observation> pair = views_of(twelve, x, 0, rng);
  pair.resize(2);
  const JointResult narrow = triangulate_joint(twelve, pair);
  ASSERT_TRUE(narrow.found);
  EXPECT_GT(narrow.mm_per_px, 3 * exact.mm_per_px);
  TriangulationOptions strict;
  strict.max_mm_per_px = 0.5 * (narrow.mm_per_px + exact.mm_per_px);
  EXPECT_FALSE(triangulate_joint(twelve, pair, strict).found);
  EXPECT_TRUE(triangulate_joint(cams, views_of(cams, x, 0, rng), strict).found);
  // One pixel of noise, 200 points: the mean error a few millimetres at 3 m (a pixel is ~2 mm).
  std::uniform_real_distribution<double> u(-600, 600), h(100, 1800);
  double sum = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), h(rng));
    const JointResult r = triangulate_joint(cams, views_of(cams, p, 1.0, rng));
    ASSERT_TRUE(r.found);
    sum += (r.point - p).norm();
  }
  EXPECT_LT(sum / 200, 3.0);
}

TEST(MultiviewTriangulation, AnOutlierCameraIsLeftOutAndASingleViewIsMissing) {
  const std::vector<Camera> cams = test::ring(6);
  std::mt19937_64 rng(5);
  const Eigen::Vector3d x(-200, 100, 1400);
  std::vector<Observation> obs = views_of(cams, x, 0.5, rng);
  obs[2].keypoint.pixel += Eigen::Vector2d(60, -45);  // 75 px off
  const JointResult r = triangulate_joint(cams, obs);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.rejected, std::vector<int>{2});
  EXPECT_LT((r.point - x).norm(), 3.0);
  // Without RANSAC the outlier drags the point by centimetres.
  TriangulationOptions no_ransac;
  no_ransac.ransac = false;
  EXPECT_GT((triangulate_joint(cams, obs, no_ransac).point - x).norm(), 10.0);
  // One view, or two that disagree: missing.
  EXPECT_FALSE(triangulate_joint(cams, {obs[0]}).found);
  std::vector<Observation> two = {obs[0], obs[2]};
  EXPECT_FALSE(triangulate_joint(cams, two).found);
  // Low confidence is no observation.
  std::vector<Observation> faint = views_of(cams, x, 0, rng, 0.05);
  EXPECT_FALSE(triangulate_joint(cams, faint).found);
}

TEST(MultiviewTriangulation, TheSeedsCodeAsItRanIsWorseOnALens) {
  // The same views of a person near the image's edge, where the lens bends most.
  const std::vector<Camera> cams = test::ring(5);
  const auto person = test::person_at(700, 400, 0.5);
  std::vector<CameraView> views;
  for (std::size_t c = 0; c < cams.size(); ++c) views.push_back({static_cast<int>(c), {test::seen(cams[c], person)}});
  const auto mean_error = [&](const ReconstructionOptions& o) {
    const Reconstruction r = reconstruct(cams, views, o);
    EXPECT_EQ(r.people.size(), 1u);
    if (r.people.empty()) return 1e9;
    double sum = 0;
    int n = 0;
    for (int k = 0; k < kJoints; ++k)
      if (r.people[0].joints[static_cast<std::size_t>(k)]) {
        sum += (*r.people[0].joints[static_cast<std::size_t>(k)] - person[static_cast<std::size_t>(k)]).norm();
        ++n;
      }
    EXPECT_EQ(n, kJoints);
    return sum / n;
  };
  const double ours = mean_error({}), ran = mean_error(seed_as_ran()), meant = mean_error(seed_as_meant());
  std::printf("mean joint error: ours %.2g mm, the seed as run %.1f mm, as meant %.1f mm\n", ours, ran, meant);
  EXPECT_LT(ours, 1e-3);
  EXPECT_GT(ran, 10.0);    // distortion ignored: centimetres
  EXPECT_GT(meant, 10.0);  // weighting does not undo a lens
}

}  // namespace
}  // namespace mcpl::multiview
