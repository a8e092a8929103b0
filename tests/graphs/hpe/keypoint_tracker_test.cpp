// Keypoints carried by optical flow: a textured image moved by a known shift carries the
// keypoints by that shift, a person the shift takes out of the image is lost, and images that
// are not grey are refused.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mcpl/hpe/keypoint_tracker.hpp"

namespace mcpl::hpe {
namespace {

cv::Mat texture(int w, int h) {
  cv::Mat noise(h, w, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(7, 7), 2.0);
  return noise;
}

cv::Mat shifted(const cv::Mat& m, double dx, double dy) {
  const cv::Mat a = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(m, out, a, m.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

multiview::Skeleton2d person_at(double x0, double y0) {
  multiview::Skeleton2d s;
  for (int j = 0; j < multiview::kJoints; ++j)
    s.joints[static_cast<std::size_t>(j)] = {Eigen::Vector2d(x0 + 7.0 * (j % 4), y0 + 9.0 * (j / 4)), j < 12 ? 0.8f : 0.1f};
  s.box = Eigen::Vector4d(x0 - 5, y0 - 5, x0 + 30, y0 + 45);
  return s;
}

TEST(KeypointTracker, CarriesTheKeypointsByTheImagesMotion) {
  const cv::Mat a = texture(320, 240);
  const cv::Mat b = shifted(a, 4.0, -3.0);
  const std::vector<multiview::Skeleton2d> people{person_at(60, 80), person_at(200, 120)};
  const auto out = track_keypoints(a, b, people);
  ASSERT_EQ(out.size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    ASSERT_TRUE(out[p]) << p;
    for (int j = 0; j < multiview::kJoints; ++j) {
      const auto& was = people[p].joints[static_cast<std::size_t>(j)];
      const auto& now = (*out[p]).joints[static_cast<std::size_t>(j)];
      EXPECT_NEAR(now.pixel.x(), was.pixel.x() + 4.0, 0.25) << p << " " << j;
      EXPECT_NEAR(now.pixel.y(), was.pixel.y() - 3.0, 0.25) << p << " " << j;
      EXPECT_EQ(now.confidence, was.confidence);  // the network's confidence is kept
    }
    EXPECT_NEAR((*out[p]).box.x(), people[p].box.x() + 4.0, 0.25);
    EXPECT_NEAR((*out[p]).box.w(), people[p].box.w() - 3.0, 0.25);
  }
}

TEST(KeypointTracker, APersonCarriedOutOfTheImageIsLost) {
  const cv::Mat a = texture(320, 240);
  const cv::Mat b = shifted(a, 12.0, 0.0);
  // At the right edge: twelve pixels to the right is outside for every keypoint.
  const std::vector<multiview::Skeleton2d> people{person_at(60, 80), person_at(309, 100)};
  const auto out = track_keypoints(a, b, people);
  EXPECT_TRUE(out[0]);
  EXPECT_FALSE(out[1]);
  // And a person with nothing to carry.
  EXPECT_FALSE(track_keypoints(a, b, {multiview::Skeleton2d{}})[0]);
}

TEST(KeypointTracker, RefusesImagesThatAreNotGreyOrDifferInSize) {
  const cv::Mat a = texture(64, 48);
  cv::Mat colour;
  cv::cvtColor(a, colour, cv::COLOR_GRAY2BGR);
  EXPECT_THROW((void)track_keypoints(a, colour, {person_at(10, 10)}), std::invalid_argument);
  EXPECT_THROW((void)track_keypoints(a, texture(32, 48), {person_at(10, 10)}), std::invalid_argument);
}

}  // namespace
}  // namespace mcpl::hpe
