#pragma once
// The skeletons the pipeline passes around: COCO-17 joints (MoveNet's order), 2D per camera with
// confidences, 3D per person with the joints that could be triangulated.
#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace mcpl::multiview {

constexpr int kJoints = 17;

// nose, left_eye, right_eye, left_ear, right_ear, left_shoulder, right_shoulder, left_elbow,
// right_elbow, left_wrist, right_wrist, left_hip, right_hip, left_knee, right_knee, left_ankle,
// right_ankle.
const std::array<const char*, kJoints>& joint_names();
// The 16 limbs drawn between joints (index pairs).
const std::vector<std::pair<int, int>>& limbs();
// CMU Panoptic's coco19 index of each COCO-17 joint (coco19 adds the neck and the body centre).
constexpr std::array<int, kJoints> kPanoptic19OfCoco17 = {1, 15, 17, 16, 18, 3, 9, 4, 10, 5, 11, 6, 12, 7, 13, 8, 14};

struct Keypoint {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // in the camera's (distorted) image
  double confidence = 0;
};

struct Skeleton2d {
  std::array<Keypoint, kJoints> joints{};
  Eigen::Vector4d box = Eigen::Vector4d::Zero();  // x0, y0, x1, y1 (pixels)
};

struct Person3d {
  std::array<std::optional<Eigen::Vector3d>, kJoints> joints{};  // millimetres; none: missing
  // Per joint: the cameras (indices into the calibration) whose views were used, and the RMS
  // reprojection error over them in pixels.
  std::array<std::vector<int>, kJoints> cameras{};
  std::array<double, kJoints> reprojection_px{};
  std::array<double, kJoints> mm_per_px{};  // the uncertainty per pixel of noise (triangulation.hpp)
  // The views the person was associated from: (camera index, person index in that camera).
  std::vector<std::pair<int, int>> views;
  int found() const {
    int n = 0;
    for (const auto& j : joints) n += j.has_value();
    return n;
  }
};

}  // namespace mcpl::multiview
