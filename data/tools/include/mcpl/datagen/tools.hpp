#pragma once
// The six articulated tools of the ToolParts dataset (Pavlasek et al. 2020), generated
// procedurally: a bar clamp, three pliers, a screwdriver and a flashlight, each a tree of parts
// (one closed mesh each, in metres, in the part's own frame) joined by URDF joints.
//
// Part names are the ToolParts classes; the pliers' two halves add a _left / _right suffix, so a
// part's class is its name without that suffix (part_class()). Every tool lies in its x-y plane
// with z up (its thickness), its long axis along x.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mcpl/datagen/mesh.hpp"
#include "mcpl/datagen/urdf.hpp"

namespace mcpl::datagen {

enum class JointType { fixed, revolute, prismatic };
std::string_view to_string(JointType t);

struct ToolPart {
  std::string name;        // link name, e.g. grey_pliers_handle_left
  std::string material;    // e.g. grey_plastic
  Eigen::Vector4d rgba;    // colour for RGB rendering
  double density = 0;      // kg/m^3 of the solid, for the URDF inertial
  std::string frame;       // where the part's frame is, in words
  Mesh mesh;               // in the part frame, metres
};

struct ToolJoint {
  std::string name;
  JointType type = JointType::fixed;
  std::string parent, child;
  UrdfPose origin;                                  // the child's frame in the parent's at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // in the joint (child) frame
  double lower = 0, upper = 0;                      // m or rad; both 0 for a fixed joint
  double effort = 0, velocity = 0;
  std::string meaning;                              // what q measures, e.g. "jaw opening (m)"
};

struct Tool {
  std::string name;         // clamp, grey_pliers, ...
  std::string description;  // one line: what kind of tool, its size
  std::vector<ToolPart> parts;    // parts[0] is the root link
  std::vector<ToolJoint> joints;  // one per non-root part, parents before children
};

// The six names, in the order of the paper's Table 1.
const std::vector<std::string>& tool_names();
// Builds one tool; throws std::invalid_argument naming the known tools if `name` is not one.
Tool make_tool(std::string_view name);
// Builds the named tools (all six if `names` is empty), rejecting an unknown name before building.
std::vector<Tool> make_tools(const std::vector<std::string>& names);

// The ToolParts class of a part: its name without a trailing _left or _right.
std::string part_class(std::string_view part_name);

// The mesh file of a part, relative to the tool's URDF: meshes/<part>.stl.
std::string mesh_file(const ToolPart& p);
UrdfRobot to_urdf(const Tool& t);

// Forward kinematics: every part's pose in the root frame for joint values q (by joint name;
// a joint missing from q is at the lower end of its range, a fixed joint at 0).
std::map<std::string, Eigen::Isometry3d> part_poses(const Tool& t, const std::map<std::string, double>& q = {});
// The transform of a URDF origin (xyz, then fixed-axis roll, pitch, yaw).
Eigen::Isometry3d to_isometry(const UrdfPose& p);
// Bounding box of the whole tool (every part's mesh placed by part_poses) in the root frame.
Eigen::AlignedBox3d tool_bounds(const Tool& t, const std::map<std::string, double>& q = {});

// The files of one tool, as bytes, by path relative to the output folder:
// <tool>/<tool>.urdf and <tool>/meshes/<part>.stl.
std::map<std::string, std::string> tool_files(const Tool& t);
// Writes tool_files() under out_dir; returns the paths written. Throws naming the path on failure.
std::vector<std::filesystem::path> write_tool(const Tool& t, const std::filesystem::path& out_dir);

// Writes every tool (write_tool) and the folder's README.md (objects_readme); returns the paths.
std::vector<std::filesystem::path> write_objects(const std::vector<Tool>& tools, const std::filesystem::path& out_dir);

// The text `mcpl objects` prints for a tool: its parts (class, triangles, size), its joints.
std::string tool_summary(const Tool& t);
// README.md of an output folder: the tools, their parts, joints, limits, sizes and triangles.
std::string objects_readme(const std::vector<Tool>& tools);

}  // namespace mcpl::datagen
