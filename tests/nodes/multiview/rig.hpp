#pragma once
// A camera rig and people for the tests, made here so the tests need no outside data: HD
// cameras (1920 x 1080, a focal length of 1600 px and a lens like Panoptic's) on a circle of
// 3 m around the origin at head height, looking at the centre; standing people of COCO-17
// joints (millimetres, z up) placed on the floor.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/multiview/camera.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::multiview::test {

inline Camera ring_camera(int i, int n, double radius_mm = 3000) {
  const double a = 2 * M_PI * i / n;
  const Eigen::Vector3d centre(radius_mm * std::cos(a), radius_mm * std::sin(a), 1500 + 200 * std::sin(3 * a));
  const Eigen::Vector3d target(0, 0, 1000);
  // Camera axes: z towards the target, x to the right, y down (the image's).
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d(0, 0, 1)).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Camera c;
  c.name = "cam" + std::to_string(i);
  c.R.row(0) = x.transpose();
  c.R.row(1) = y.transpose();
  c.R.row(2) = z.transpose();
  c.t = -c.R * centre;
  c.K << 1600 + 10 * i, 0, 960 + 3 * i, 0, 1595 + 10 * i, 540 - 2 * i, 0, 0, 1;
  c.distortion = {-0.22, 0.20, 0.0002, -0.0006, 0.018};
  c.width = 1920;
  c.height = 1080;
  return c;
}

inline std::vector<Camera> ring(int n) {
  std::vector<Camera> cams;
  for (int i = 0; i < n; ++i) cams.push_back(ring_camera(i, n));
  return cams;
}

// A standing person at (x, y) on the floor, turned by `heading` radians, the arms a little out.
inline std::array<Eigen::Vector3d, kJoints> person_at(double x, double y, double heading) {
  // (right of the body, forward, up) in millimetres, COCO-17 order.
  const double j[kJoints][3] = {{0, 90, 1640},   {-35, 75, 1670},  {35, 75, 1670},  {-75, 20, 1650}, {75, 20, 1650},  {-190, 0, 1440},
                                {190, 0, 1440},  {-260, 30, 1160}, {260, 30, 1160}, {-300, 90, 900}, {300, 90, 900},  {-110, 0, 960},
                                {110, 0, 960},   {-120, 20, 520},  {120, 20, 520},  {-125, -20, 90}, {125, -20, 90}};
  const Eigen::Matrix3d r = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::array<Eigen::Vector3d, kJoints> out;
  for (int k = 0; k < kJoints; ++k) out[static_cast<std::size_t>(k)] = r * Eigen::Vector3d(j[k][0], j[k][1], j[k][2]) + Eigen::Vector3d(x, y, 0);
  return out;
}

// The person as a camera sees it (joints outside the image left at confidence 0).
inline Skeleton2d seen(const Camera& c, const std::array<Eigen::Vector3d, kJoints>& p, double confidence = 0.9) {
  Skeleton2d s;
  for (int k = 0; k < kJoints; ++k) {
    const auto px = c.project(p[static_cast<std::size_t>(k)]);
    if (!px || !c.inside(*px)) continue;
    s.joints[static_cast<std::size_t>(k)] = {*px, confidence};
  }
  return s;
}

}  // namespace mcpl::multiview::test
