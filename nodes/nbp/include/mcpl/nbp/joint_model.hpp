#pragma once
// JointModel from a loaded URDF edge (double precision, CPU side; the fixed-point one for the
// hardware is a cast of it).
#include "mcpl/geometry/eigen.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/nbp/pairwise.hpp"

namespace mcpl::nbp {

inline JointModel<double> joint_model(const model::Edge& e) {
  JointModel<double> j;
  switch (e.type) {
    case model::JointType::revolute: j.kind = JointKind::revolute; break;
    case model::JointType::continuous: j.kind = JointKind::continuous; break;
    case model::JointType::prismatic: j.kind = JointKind::prismatic; break;
    case model::JointType::fixed: j.kind = JointKind::fixed; break;
  }
  j.origin = geometry::dual_quat_from_isometry(e.origin);
  if (e.movable()) j.axis = geometry::vec3_from_eigen(e.axis);
  j.axis_point = geometry::vec3_from_eigen(e.axis_point);
  j.lower = e.lower;
  j.upper = e.upper;
  return j;
}

}  // namespace mcpl::nbp
