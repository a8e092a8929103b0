#pragma once
// Gaze point alignment (the second seed paper, Section 2.2): the head moves, so the fixations of
// the last frames are carried into the current frame through the homographies between
// consecutive frames. SIFT keypoints around the gaze, FLANN matching with Lowe's ratio test,
// a RANSAC homography from the previous frame to this one; every stored point is moved by it
// and the current fixation joins them. The window keeps the fixations of the last `window`
// frames (10 at 25 fps: 400 ms, as the paper).
//
// Where the keypoints are taken: in a disc around the gaze centre (the median of the aligned
// points, which is where the estimate lands; the estimate itself comes one stage later, and
// feeding it back would serialise the pipeline), with the radius adapted frame by frame for
// about `keypoints` keypoints (100, as the paper). A frame is matched in the disc of the
// previous frame's keypoints, so both see the same part of the scene; when the gaze has moved
// away (exploration, a saccade) the disc moves to it for the next frame. SIFT runs on the disc's
// bounding square only, not on the whole frame, and on that square at half its resolution
// (`detect_scale`): OpenCV's SIFT doubles its input before the first octave, so half the
// resolution costs a quarter of the pyramid and loses only keypoints finer than the frame's
// own pixels (docs/gaze.md, "Where the latency goes", measures both on the gaze error).
// The descriptors are matched by FLANN's linear index: for a hundred descriptors it is exact
// and twice as fast as its randomised kd-trees, which would be rebuilt for every frame.
//
// A pair of frames with too few matches, too few RANSAC inliers or a degenerate homography (not
// finite, folding, scaling by more than `max_scale`) is reported and the window restarts from the
// current fixation: never a crash, never a wrong carry.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace mcpl::vision {

struct AlignmentOptions {
  int window = 10;            // frames of fixations kept (the current one included)
  int keypoints = 100;        // keypoints wanted around the gaze
  double ratio = 0.75;        // Lowe's ratio test
  double ransac_px = 2.0;     // RANSAC reprojection threshold (graf1 -> graf3: 0.33 px median transfer error at 2, 1.20 at 3)
  int min_inliers = 10;       // below this the pair is not trusted
  double max_scale = 4.0;     // the homography's local scale must lie in [1 / max_scale, max_scale]
  int min_radius = 48, max_radius = 400;  // the disc's radius bounds, pixels
  double detect_scale = 0.5;  // SIFT runs on the disc's square resized by this, in (0, 1] (1: the paper's full resolution)
};

struct AlignmentStep {
  std::vector<cv::Point2d> points;  // the window's fixations in the current frame, oldest first
  std::optional<cv::Matx33d> homography;  // previous frame -> this one, when it was found
  bool restarted = false;   // the window was emptied (see why)
  std::string why;          // why it restarted: "no previous frame", "12 matches of 100 keypoints", ...
  int keypoints = 0;        // found in the disc of this frame
  int matches = 0;          // after the ratio test
  int inliers = 0;          // of the homography
  double radius = 0;        // of the disc used
  // Milliseconds per module of the paper's Table 9: SIFT (every detection of this frame), FLANN
  // with the ratio test, the homography (RANSAC and the refits), the gaze points' projection.
  double ms_sift = 0, ms_match = 0, ms_homography = 0, ms_project = 0;
};

class GazeAligner {
 public:
  explicit GazeAligner(AlignmentOptions o = {});

  // One frame (8-bit grey or BGR) and its fixation, if it has one. Throws std::invalid_argument on
  // an empty image or a change of size.
  AlignmentStep push(const cv::Mat& frame, const std::optional<cv::Point2d>& fixation);

  const AlignmentOptions& options() const { return options_; }

  // Runs SIFT once on a textured image of this size, changing nothing: its first call sets up
  // tables and takes several times a call's time, which a pipeline would pay on its first frame.
  void warm_up(cv::Size size);

 private:
  struct Held {
    cv::Point2d point;
    long age;  // frames since its fixation
  };
  AlignmentOptions options_;
  cv::Ptr<cv::SIFT> sift_;
  cv::FlannBasedMatcher matcher_;
  std::vector<cv::KeyPoint> prev_keys_;
  cv::Mat prev_desc_;
  cv::Size size_;
  std::deque<Held> held_;
  std::optional<cv::Point2d> centre_;  // the aligned points' median: where the gaze is
  cv::Point2d prev_centre_;            // where prev_keys_ were taken
  double radius_;
  bool have_prev_ = false;

  void detect(const cv::Mat& grey, const cv::Point2d& centre, double radius, std::vector<cv::KeyPoint>& keys, cv::Mat& desc);
};

// The homography between two images from SIFT, FLANN, the ratio test and RANSAC, on the whole
// images: for checking the alignment on real image pairs (the reprojection error against a
// known homography). Empty when it cannot be found.
std::optional<cv::Matx33d> find_homography(const cv::Mat& from, const cv::Mat& to, const AlignmentOptions& o = {}, int* inliers = nullptr);

}  // namespace mcpl::vision
