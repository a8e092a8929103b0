#pragma once
// The ToolParts dataset's layout, read and written:
//   ROOT/images/SPLIT/ID_rgb.png        8-bit colour
//   ROOT/images/SPLIT/ID_depth.png      16-bit millimetres, 0 = no reading
//   ROOT/annotations/ID_poses.yaml      per part: pose [x, y, z, qw, qx, qy, qz] (metres, camera
//                                       frame) and label; mcpl adds a `mcpl:` map (camera,
//                                       object, urdf, joints, clutter) that other readers ignore
//   ROOT/annotations/ID_labels.png      16-bit part labels
// with ID = <scene>_<10 digits>.
#include <filesystem>
#include <string>
#include <vector>

#include "mcpl/scene/frame.hpp"

namespace mcpl::scene {

void write_toolparts(const std::filesystem::path& root, const std::string& split, const Frame& f);

// `path` is any file of the frame (its rgb, depth, poses or labels file) or the prefix
// ROOT/images/SPLIT/ID. Ground truth is optional (a frame without a poses file has no parts).
Frame read_toolparts(const std::filesystem::path& path);

// Every frame under ROOT (each split), as the prefixes read_toolparts takes, in name order.
std::vector<std::filesystem::path> list_toolparts(const std::filesystem::path& root);

}  // namespace mcpl::scene
