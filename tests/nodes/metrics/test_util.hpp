#pragma once
// Shared helpers of the metrics tests: the shipped tools, and rigid motions.
#include <map>
#include <string>

#include <Eigen/Geometry>

#include "mcpl/model/model.hpp"

namespace mcpl::metrics::test {

// The shipped tool, loaded once per test program.
inline const model::ArticulatedModel& tool(const std::string& name) {
  static std::map<std::string, model::ArticulatedModel> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, model::load_urdf(std::string(MCPL_SOURCE_DIR) + "/data/objects/" + name + "/" + name + ".urdf"))
             .first;
  return it->second;
}

inline Eigen::Isometry3d rotation_about(const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double angle) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  m.translation() = point - m.linear() * point;
  return m;
}

inline Eigen::Isometry3d pose(double ax, double ay, double az, const Eigen::Vector3d& t) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  m.translation() = t;
  return m;
}

}  // namespace mcpl::metrics::test
