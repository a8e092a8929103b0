#pragma once
// An articulated object as the Markov random field of Pull Message Passing NBP: one part (node)
// per URDF link with a visual geometry, one edge per joint chain between two such links.
// See docs/model.md for the conventions; in short:
//   - the object frame is the root part's link frame;
//   - parts are in depth-first order from the root (siblings in URDF document order), so part 0
//     is the root and edge e joins part e + 1 (its child) to a parent of smaller index;
//   - an edge's child pose given its parent at joint value q is
//       relative_pose(q) = origin * M(q),
//     M(q) the joint's motion in the child part frame: a rotation by q about the line through
//     axis_point along axis (revolute, continuous), a translation by q * axis (prismatic), the
//     identity (fixed).
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/model/error.hpp"
#include "mcpl/model/mesh.hpp"
#include "mcpl/model/resolve.hpp"

namespace mcpl::model {

enum class JointType { revolute, continuous, prismatic, fixed };
std::string_view to_string(JointType type) noexcept;

// A URDF <mimic>: value = multiplier * value(joint) + offset, used when the configuration does
// not give this joint's value.
struct Mimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Part {
  std::string name;                    // the link's name
  Mesh mesh;                           // every visual of the link, in the link (part) frame
  std::size_t source_triangles = 0;    // triangles as loaded, before any simplification
  std::optional<Eigen::Vector4d> rgba; // the first visual material colour the URDF gives
  std::vector<std::string> sources;    // per visual: the resolved mesh file, or "box", ...
  std::optional<std::size_t> parent_edge;  // the edge to the parent; none for the root

  std::size_t triangle_count() const noexcept { return mesh.triangle_count(); }
};

struct Edge {
  // The movable joint of the chain; in a chain of fixed joints only, the joint whose child is
  // the child part.
  std::string name;
  JointType type = JointType::fixed;
  std::size_t parent = 0;  // part indices
  std::size_t child = 0;
  // Child part frame in the parent part frame at joint value 0 (the chain's fixed transforms
  // and the joint origin composed).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  // Unit joint axis in the child part frame; zero for fixed.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  // A point of the rotation axis in the child part frame: the joint frame's origin. Zero unless
  // fixed joints follow the movable one in the chain.
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  // Limits: the URDF's for revolute and prismatic; [-pi, pi] for continuous (bounded() false:
  // any value is accepted, the range is the full turn); [0, 0] for fixed.
  double lower = 0.0;
  double upper = 0.0;
  std::optional<Mimic> mimic;
  // The chain as written in the URDF: link, joint, link, ..., joint, link (parent part first).
  std::vector<std::string> chain;

  bool movable() const noexcept { return type != JointType::fixed; }
  bool bounded() const noexcept { return type != JointType::continuous; }
  // The value used when a configuration does not give one: 0 if within the limits, else the
  // midpoint of the limits.
  double default_value() const noexcept;
  // Child part pose in the parent part frame at joint value q (no limit check).
  Eigen::Isometry3d relative_pose(double q) const;
  // relative_pose(lower), relative_pose(upper): the pairwise potential's dq_min and dq_max.
  std::pair<Eigen::Isometry3d, Eigen::Isometry3d> limit_poses() const;
  // "parent -> j1 -> link -> j2 -> child", for messages.
  std::string chain_text() const;
};

// Joint name -> value (radians or metres).
using JointConfiguration = std::map<std::string, double, std::less<>>;

struct FkOptions {
  // Values outside the limits are an error unless clamp is set (then they are clamped).
  bool clamp = false;
  // Names that are not a movable edge joint are an error unless this is set (then ignored).
  bool allow_unknown_joints = false;
};

struct LoadOptions {
  PackageSearch packages;            // package:// lookup (--package-path, ROS_PACKAGE_PATH)
  // false: only the graph; mesh files are neither resolved nor read (those parts have empty
  // meshes and `sources` holds the names as written); primitives are still generated.
  bool load_meshes = true;
  // Per part: first simplified as far as its surface stays within mesh_tolerance (metres; 0:
  // not), then to at most triangle_budget triangles (0: no cap).
  double mesh_tolerance = 0;
  std::size_t triangle_budget = 0;
  SimplifyOptions simplify;
  int primitive_segments = 32;       // for cylinder and sphere visuals
};

class ArticulatedModel {
 public:
  const std::string& name() const noexcept { return name_; }            // <robot name>
  const std::filesystem::path& source() const noexcept { return source_; }  // the URDF
  const std::vector<Part>& parts() const noexcept { return parts_; }
  const std::vector<Edge>& edges() const noexcept { return edges_; }
  static constexpr std::size_t root() noexcept { return 0; }
  // Loader remarks that are not errors (ignored joints above the root, simplification that
  // stopped above its budget, urdfdom warnings).
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }

  std::optional<std::size_t> find_part(std::string_view link) const;
  std::optional<std::size_t> find_edge(std::string_view joint) const;
  const Part& part(std::string_view link) const;   // ModelError if absent
  const Edge& edge(std::string_view joint) const;  // ModelError if absent
  // Parts joined to `part` by an edge (its parent first, then its children).
  std::vector<std::size_t> neighbours(std::size_t part) const;
  std::size_t triangle_count() const;

  // Every movable joint at its default value.
  JointConfiguration default_configuration() const;
  // The value FK uses for edge e: the configuration's, else the mimicked joint's through the
  // mimic, else the default; checked against the limits (or clamped). ModelError on a
  // non-finite value or one outside the limits.
  double joint_value(std::size_t e, const JointConfiguration& q, const FkOptions& o = {}) const;
  // Every part's pose in the object (root part) frame. ModelError on a bad configuration
  // (unknown joint, non-finite value, value outside the limits), naming the joint.
  std::vector<Eigen::Isometry3d> forward_kinematics(const JointConfiguration& q = {},
                                                    const FkOptions& o = {}) const;
  // A table of parts (triangles, sources) and edges (type, limits), for the CLI.
  std::string summary() const;

 private:
  friend class UrdfLoader;
  void check_configuration(const JointConfiguration& q, const FkOptions& o) const;

  std::string name_;
  std::filesystem::path source_;
  std::vector<Part> parts_;
  std::vector<Edge> edges_;
  std::vector<std::string> warnings_;
};

// Loads a URDF file and its meshes. Throws ModelError (naming the file and the link or joint)
// on any bad input: see docs/model.md.
ArticulatedModel load_urdf(const std::filesystem::path& file, const LoadOptions& options = {});
// The same from the URDF's text; `source` names it in messages and relative mesh names are
// resolved against source's directory.
ArticulatedModel parse_urdf(const std::string& xml, const std::filesystem::path& source,
                            const LoadOptions& options = {});

}  // namespace mcpl::model
