// Gaze alignment on a real photograph moved by known homographies (a head turning, rolling and
// leaning in): the fixations of past frames land where the same world point is now; a frame
// with no texture restarts the window with a reason, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/vision/gaze_alignment.hpp"

namespace mcpl::vision {
namespace {

namespace fs = std::filesystem;

// Debian's opencv-doc (scripts/setup.sh installs it): real photographs and a homography pair.
const fs::path kData = "/usr/share/doc/opencv-doc/examples/data";

cv::Mat photo(const std::string& name) {
  cv::Mat m = cv::imread((kData / name).string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty()) << kData / name << " (package opencv-doc)";
  return m;
}

// A 1600 x 1000 world: a real photograph (a building against the sky), which the 1280 x 720
// camera pans across.
cv::Mat scene() {
  cv::Mat big;
  cv::resize(photo("home.jpg"), big, cv::Size(1600, 1000));
  return big;
}

// The camera at time t: the scene seen through a homography (a slow pan, a little roll and zoom).
cv::Matx33d camera_at(int t) {
  const double a = 0.004 * t, s = 1 + 0.003 * t, tx = -100 - 4.0 * t, ty = -120 + 2.0 * t;
  return cv::Matx33d(s * std::cos(a), -s * std::sin(a), tx, s * std::sin(a), s * std::cos(a), ty, 0, 0, 1);
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2d& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

// At the paper's full resolution and at the default half (SIFT on the disc resized by 0.5): the
// carried points stay within 1.5 px of the world point either way.
void expect_points_land(double detect_scale) {
  SCOPED_TRACE("detect_scale " + std::to_string(detect_scale));
  const cv::Mat world = scene();
  const cv::Point2d target(800, 520);  // a world point the wearer looks at
  AlignmentOptions o;
  o.detect_scale = detect_scale;
  GazeAligner al(o);
  AlignmentStep s;
  for (int t = 0; t < 15; ++t) {
    cv::Mat frame;
    cv::warpPerspective(world, frame, cv::Mat(camera_at(t)), cv::Size(1280, 720));
    s = al.push(frame, apply(camera_at(t), target));
    if (t == 0) {
      EXPECT_EQ(s.why, "no previous frame");
      continue;
    }
    ASSERT_FALSE(s.restarted) << "frame " << t << ": " << s.why;
    ASSERT_TRUE(s.homography.has_value());
    EXPECT_GT(s.inliers, 10);
    const cv::Point2d now = apply(camera_at(t), target);
    for (const cv::Point2d& p : s.points) EXPECT_LT(cv::norm(p - now), 1.5) << "frame " << t;
  }
  EXPECT_EQ(s.points.size(), 10u);  // the window: the last 10 frames
  EXPECT_GT(s.keypoints, 30);
  EXPECT_LT(s.keypoints, 400);  // the disc adapts towards 100
}

TEST(GazeAlignment, PastFixationsLandOnTheWorldPointInTheCurrentFrame) {
  expect_points_land(1.0);
  expect_points_land(0.5);
  AlignmentOptions bad;
  bad.detect_scale = 0;
  EXPECT_THROW(GazeAligner{bad}, std::invalid_argument);
  bad.detect_scale = 1.5;
  EXPECT_THROW(GazeAligner{bad}, std::invalid_argument);
}

TEST(GazeAlignment, AFrameWithoutTextureRestartsTheWindowAndSaysWhy) {
  const cv::Mat world = scene();
  GazeAligner al;
  cv::Mat frame;
  cv::warpPerspective(world, frame, cv::Mat(camera_at(0)), cv::Size(1280, 720));
  (void)al.push(frame, cv::Point2d(600, 400));
  (void)al.push(frame, cv::Point2d(601, 400));
  const cv::Mat blank(720, 1280, CV_8UC3, cv::Scalar(90, 90, 90));
  const AlignmentStep s = al.push(blank, cv::Point2d(602, 400));
  EXPECT_TRUE(s.restarted);
  EXPECT_NE(s.why.find("matches"), std::string::npos) << s.why;
  EXPECT_EQ(s.points.size(), 1u);  // only the current fixation
  // No fixation and no texture: nothing to align, nothing held, no crash.
  const AlignmentStep e = al.push(blank, std::nullopt);
  EXPECT_TRUE(e.points.empty());
  EXPECT_THROW((void)al.push(cv::Mat(), std::nullopt), std::invalid_argument);
  EXPECT_THROW((void)al.push(cv::Mat(100, 100, CV_8UC3), std::nullopt), std::invalid_argument);  // another size
}

// The real pair with a known homography (graf1 -> graf3, H1to3p): the one found maps the image's
// points within a few pixels of where the true one does.
TEST(GazeAlignment, TheHomographyOfARealViewpointChangeIsFound) {
  const cv::Mat a = photo("graf1.png"), b = photo("graf3.png");
  cv::FileStorage fsr((kData / "H1to3p.xml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fsr.isOpened());
  cv::Mat truth;
  fsr.getFirstTopLevelNode() >> truth;
  ASSERT_EQ(truth.rows, 3);
  int inliers = 0;
  const auto h = find_homography(a, b, {}, &inliers);
  ASSERT_TRUE(h.has_value());
  EXPECT_GT(inliers, 50);
  // The transfer error over a grid of the first image's points that the second image sees.
  std::vector<double> err;
  for (int y = 50; y < a.rows - 50; y += 25)
    for (int x = 50; x < a.cols - 50; x += 25) {
      const cv::Point2d p(x, y), q = apply(cv::Matx33d(truth), p);
      if (q.x < 0 || q.y < 0 || q.x >= b.cols || q.y >= b.rows) continue;
      err.push_back(cv::norm(apply(*h, p) - q));
    }
  ASSERT_GT(err.size(), 100u);
  std::sort(err.begin(), err.end());
  const double median = err[err.size() / 2], p95 = err[err.size() * 95 / 100];
  std::printf("graf1 -> graf3: %d inliers, transfer error median %.2f px, 95th percentile %.2f px, worst %.2f px\n", inliers, median, p95, err.back());
  EXPECT_LT(median, 1.0);
  EXPECT_LT(p95, 2.0);
  // The classic box pair: an object found in a cluttered scene.
  int box_inliers = 0;
  EXPECT_TRUE(find_homography(photo("box.png"), photo("box_in_scene.png"), {}, &box_inliers).has_value());
  EXPECT_GT(box_inliers, 15);
}

}  // namespace
}  // namespace mcpl::vision
