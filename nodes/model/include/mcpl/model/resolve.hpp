#pragma once
// Mesh file names as URDF authors write them:
//   meshes/jaw.stl                  relative to the directory of the URDF file
//   /abs/jaw.stl                    absolute
//   file:///abs/jaw.stl             file URI (percent-escapes decoded); file://meshes/jaw.stl is
//                                   read as relative to the URDF's directory
//   package://NAME/meshes/jaw.stl   ROS package: NAME looked up in the search roots below
// A package root is searched, in order, as: the root itself if its directory name is NAME or its
// package.xml says <name>NAME</name>; ROOT/NAME if it is a directory; then ROOT's subdirectories
// (depth-first, at most 4 levels, not below a package, hidden directories skipped) for a
// package.xml with <name>NAME</name>. Roots: PackageSearch::package_paths first (the CLI's
// --package-path), then the entries of ROS_PACKAGE_PATH (colon-separated), then PREFIX/share for
// each PREFIX of AMENT_PREFIX_PATH (ROS 2), each in order. Last, if no root has it, the
// directories above the URDF: the nearest one named NAME or whose package.xml names NAME (a URDF
// inside its own package loads with no search path at all).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mcpl::model {

struct PackageSearch {
  std::vector<std::filesystem::path> package_paths;  // searched first, in order
  bool use_ros_package_path = true;                   // then ROS_PACKAGE_PATH's entries
  bool use_ament_prefix_path = true;                  // then AMENT_PREFIX_PATH's PREFIX/share
  bool search_urdf_ancestors = true;                  // last, the URDF's enclosing package
};

struct SearchRoot {
  std::filesystem::path path;
  std::string origin;  // "package path", "ROS_PACKAGE_PATH" or "AMENT_PREFIX_PATH", for messages
};

// The roots a package:// name is looked up in, in order (the environment is read now; the
// URDF's ancestors are not roots: resolve_uri tries them last).
std::vector<SearchRoot> package_search_roots(const PackageSearch& search);

// The directory of package `name`, or nullopt.
std::optional<std::filesystem::path> find_package(std::string_view name,
                                                  const std::vector<SearchRoot>& roots);

// The file `uri` names; base_dir is the URDF's directory (relative names, the ancestor search).
// Existence of the file itself is not checked (load_mesh does), but a
// package:// name must resolve. Throws ModelError(uri, "", reason) for an unknown package (the
// message lists every root searched), an unsupported scheme (http://, model://, ...) or an empty
// name.
std::filesystem::path resolve_uri(std::string_view uri, const std::filesystem::path& base_dir,
                                  const PackageSearch& search);

}  // namespace mcpl::model
