#pragma once
// A calibrated camera: a world point X is seen at the pixel K * distort(R X + t), with OpenCV's
// (and CMU Panoptic's) five-coefficient lens model. World units are millimetres throughout.
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

namespace mcpl::multiview {

struct Camera {
  std::string name;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world -> camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // millimetres
  std::array<double, 5> distortion{};               // k1, k2, p1, p2, k3
  int width = 0, height = 0;                        // pixels (0: unknown)

  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const { return R * world + t; }
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
  // The pixel where a world point is seen, distortion applied; none behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;
  // Normalised image coordinates (x / z, y / z) -> distorted normalised coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  // A pixel -> its undistorted normalised coordinates (the distortion inverted by Newton's
  // method). None when the inversion does not converge (far outside the lens model's range).
  std::optional<Eigen::Vector2d> normalised(const Eigen::Vector2d& pixel) const;
  // Pixels per unit of normalised coordinate (the focal length, the mean of fx and fy).
  double focal() const { return 0.5 * (K(0, 0) + K(1, 1)); }
  bool inside(const Eigen::Vector2d& pixel) const {
    return width <= 0 || (pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < width && pixel.y() < height);
  }
};

// Why a camera cannot be used ("" when it can): a non-finite entry, a focal length that is not
// positive, an R that is not a rotation (R R^T = I and det R = +1 within 1e-3).
std::string camera_problem(const Camera& c);

}  // namespace mcpl::multiview
