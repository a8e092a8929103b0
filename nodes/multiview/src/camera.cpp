// The camera model (mcpl/multiview/camera.hpp).
#include "mcpl/multiview/camera.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace mcpl::multiview {

Eigen::Vector2d Camera::distort(const Eigen::Vector2d& u) const {
  const double x = u.x(), y = u.y(), r2 = x * x + y * y;
  const auto& d = distortion;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x), y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = to_camera(world);
  if (!(c.z() > 1e-9)) return std::nullopt;
  const Eigen::Vector2d d = distort({c.x() / c.z(), c.y() / c.z()});
  const Eigen::Vector3d p = K * Eigen::Vector3d(d.x(), d.y(), 1);
  return Eigen::Vector2d(p.x() / p.z(), p.y() / p.z());
}

std::optional<Eigen::Vector2d> Camera::normalised(const Eigen::Vector2d& pixel) const {
  // The distorted normalised point, then Newton's method on distort(u) = target.
  const Eigen::Vector3d h = K.inverse() * Eigen::Vector3d(pixel.x(), pixel.y(), 1);
  const Eigen::Vector2d target(h.x() / h.z(), h.y() / h.z());
  Eigen::Vector2d u = target;
  const auto& d = distortion;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d f = distort(u) - target;
    if (f.norm() < 1e-12) return u;
    const double x = u.x(), y = u.y(), r2 = x * x + y * y;
    const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dradial = d[0] + r2 * (2 * d[1] + 3 * r2 * d[4]);  // d radial / d r2
    Eigen::Matrix2d j;
    j(0, 0) = radial + 2 * x * x * dradial + 2 * d[2] * y + 6 * d[3] * x;
    j(0, 1) = 2 * x * y * dradial + 2 * d[2] * x + 2 * d[3] * y;
    j(1, 0) = 2 * x * y * dradial + 2 * d[2] * x + 2 * d[3] * y;
    j(1, 1) = radial + 2 * y * y * dradial + 6 * d[2] * y + 2 * d[3] * x;
    if (!(std::abs(j.determinant()) > 1e-12)) return std::nullopt;
    u -= j.inverse() * f;
    if (!u.allFinite()) return std::nullopt;
  }
  if ((distort(u) - target).norm() < 1e-9) return u;
  return std::nullopt;
}

std::string camera_problem(const Camera& c) {
  if (!c.K.allFinite() || !c.R.allFinite() || !c.t.allFinite()) return "a calibration entry that is not a finite number";
  for (double v : c.distortion)
    if (!std::isfinite(v)) return "a distortion coefficient that is not a finite number";
  if (!(c.K(0, 0) > 0) || !(c.K(1, 1) > 0)) return "a focal length that is not positive";
  if (std::abs(c.K(2, 0)) > 1e-9 || std::abs(c.K(2, 1)) > 1e-9 || std::abs(c.K(2, 2) - 1) > 1e-9) return "an intrinsic matrix whose last row is not [0, 0, 1]";
  const double off = (c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-3) return "an R that is not a rotation (R R^T differs from I by " + std::to_string(off) + ")";
  const double det = c.R.determinant();
  if (std::abs(det - 1) > 1e-3) return "an R that is not a rotation (det R = " + std::to_string(det) + ")";
  return "";
}

}  // namespace mcpl::multiview
