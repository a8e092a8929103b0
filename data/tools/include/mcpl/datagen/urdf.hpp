#pragma once
// A small, exact URDF writer: the robot as plain structs, written as XML with a fixed layout and
// fixed number formats, so the same model always gives the same bytes.
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace mcpl::datagen {

struct UrdfPose {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // fixed-axis roll, pitch, yaw (URDF's convention)
};

struct UrdfInertial {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // centre of mass in the link frame
  double mass = 0;                                   // kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero(); // kg m^2, about the centre of mass
};

struct UrdfLink {
  std::string name;
  std::string mesh;           // file name as written in the URDF (relative to the URDF file)
  std::string material;       // material name
  Eigen::Vector4d rgba = Eigen::Vector4d::Ones();
  std::optional<UrdfInertial> inertial;
  bool collision = true;      // repeat the mesh as the collision geometry
  std::string comment;        // written as an XML comment before the link (may be empty)
};

struct UrdfJoint {
  std::string name, type;     // type: fixed, revolute, continuous, prismatic
  std::string parent, child;
  UrdfPose origin;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // revolute, continuous, prismatic
  double lower = 0, upper = 0;                      // revolute, prismatic (rad or m)
  double effort = 0, velocity = 0;                  // revolute, continuous, prismatic
  std::string comment;
};

struct UrdfRobot {
  std::string name;
  std::string comment;        // written as an XML comment after the declaration
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
};

// The URDF text. Throws std::invalid_argument on a name that is empty or not [A-Za-z0-9_.-/],
// a joint naming a link that does not exist, an unknown joint type, inverted limits, a zero axis
// or a comment containing "--".
std::string urdf_xml(const UrdfRobot& robot);

// Fixed-point text with at most `decimals` decimals, trailing zeros removed ("0.12", "3", "0").
std::string format_fixed(double v, int decimals);
// Shortest of the general format with 7 significant digits ("2.5e-05", "0.1234568").
std::string format_general(double v);

}  // namespace mcpl::datagen
