#pragma once
// Triangulation of one joint from its views (the third seed paper, Eqs. 3.1-3.7), done as the
// seed meant it and with what its code lacks:
//   the observations undistorted through each camera's lens model (the seed's code never did);
//   the linear solution x = (A^T W A)^-1 A^T W B, two rows per camera (u P3 - P1, v P3 - P2);
//   weighted passes that run (the seed's were dead code): w = w_s w_d, w_s the confidence c
//   (c^2 below 0.4, as the seed's code), w_d = (f / z)^2 from the previous pass, which turns each
//   row's algebraic residual into pixels at the joint's depth in that camera;
//   RANSAC over pairs of cameras on the reprojection error in pixels, so that a camera whose
//   view is wrong (a mis-detection, a bad calibration) is left out, and the fit redone on the
//   cameras that agree;
//   a joint that fewer than two cameras agree on is missing, not guessed.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mcpl/multiview/camera.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::multiview {

struct Observation {
  int camera = 0;  // index into the cameras
  Keypoint keypoint;
};

struct TriangulationOptions {
  double min_confidence = 0.1;  // a keypoint below this is no observation
  double low_confidence = 0.4;  // below this the confidence weight is squared (the seed's)
  bool undistort = true;        // false: pixels through K alone (the seed's code)
  int weighted_passes = 3;      // 0: the linear solution only (the seed's code as it ran)
  bool ransac = true;           // over camera pairs on the reprojection error
  double inlier_px = 15;        // a camera agrees when it sees the point within this
  int max_pairs = 64;           // camera pairs tried at most (all of them when fewer)
  std::uint64_t seed = 1;       // of the pairs' draw when there are more
  // A joint whose position is more uncertain than this per pixel of image noise is missing
  // (0: every joint two cameras agree on is kept). Two cameras at a narrow angle fix the depth
  // poorly: at 3.5 m, 19 degrees apart, one pixel is 7 mm along the rays.
  double max_mm_per_px = 0;
};

struct JointResult {
  bool found = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<int> cameras;   // the cameras used (inliers)
  std::vector<int> rejected;  // observations left out by RANSAC
  double reprojection_px = 0;  // RMS over the cameras used
  // The point's largest standard deviation (mm) per pixel of independent noise on each view:
  // from the projections' Jacobians at the point (the covariance (J^T J)^-1 for 1 px noise).
  double mm_per_px = 0;
};

// The observations are of one joint in distinct cameras.
JointResult triangulate_joint(const std::vector<Camera>& cameras, const std::vector<Observation>& obs, const TriangulationOptions& o = {});

// Every joint of a person from its associated views (camera index, skeleton).
Person3d triangulate_person(const std::vector<Camera>& cameras, const std::vector<std::pair<int, const Skeleton2d*>>& views,
                            const TriangulationOptions& o = {});

// The reprojection error (pixels) of a world point in a camera, against an observed pixel;
// infinite behind the camera.
double reprojection_px(const Camera& c, const Eigen::Vector3d& point, const Eigen::Vector2d& pixel);

}  // namespace mcpl::multiview
