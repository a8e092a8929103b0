#pragma once
// One RGB-D frame of a table-top scene and its ground truth, as the pose estimators read it and
// the scene generator writes it. Two on-disk layouts: the ToolParts dataset's (toolparts.hpp),
// which the real data uses, and BOP's (bop.hpp), the field's common format.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcpl::scene {

// Bad or inconsistent scene data: the message names the file and what is wrong.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Camera {
  int width = 640;
  int height = 480;
  double fx = 536.544, fy = 537.666, cx = 324.150, cy = 224.299;  // the ToolParts camera
  static Camera toolparts() { return Camera{}; }
};

// A part's ground truth: its pose in the camera frame and the label its pixels carry.
struct PartAnnotation {
  std::string name;
  int label = 0;
  Eigen::Isometry3d camera_T_part = Eigen::Isometry3d::Identity();
};

// An object in the scene, as mcpl's generator records it: enough to render the scene again.
struct ObjectInstance {
  std::string name;                      // e.g. "clamp", "box_1"
  std::string urdf;                      // relative to the annotation file's folder, or absolute
  std::map<std::string, double> joints;  // its articulation
  bool target = false;                   // the object to estimate; the others are clutter
};

// The table: the plane n . x + d = 0 in the camera frame, n pointing up (towards the camera).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
};

struct Frame {
  std::string id;  // "<scene>_<10 digits>"
  Camera camera;
  cv::Mat rgb;     // CV_8UC3, OpenCV's BGR order
  cv::Mat depth;   // CV_16UC1, millimetres, 0 = no reading
  cv::Mat labels;  // CV_16UC1, the label of the part seen at each pixel, 0 = none
  std::vector<PartAnnotation> parts;
  // What mcpl's generator also records (empty for foreign data).
  std::vector<ObjectInstance> objects;  // the target first, then the clutter
  std::optional<Plane> table;
  cv::Mat depth_gt;                     // CV_16UC1 mm: the noise-free rendering, when known
  std::filesystem::path annotation_dir; // where the annotations were read from; objects' URDF
                                        // paths are relative to it

  const ObjectInstance* target() const;

  // Depth in metres at a pixel (0 for no reading).
  double depth_m(int u, int v) const { return depth.at<std::uint16_t>(v, u) * 1e-3; }
  const PartAnnotation* part(const std::string& name) const;
};

// Checks sizes and types against the camera, and poses for finite values; throws SceneError
// naming `where` (a file or frame id) and the problem.
void validate(const Frame& f, const std::string& where);

// The frame as a camera with a `step` times coarser sensor would see it: pixel (u, v) of the
// result is pixel (step u, step v) of f (every image sampled, never averaged: a depth reading or
// a label stays one the sensor made), the image ceil(width / step) x ceil(height / step), and
// fx, fy, cx, cy divided by step (pixel centres at integer coordinates, so pixel step u's
// centre, u * step, maps to u). Poses and annotations are unchanged. step 1 returns f.
// SceneError for step < 1.
Frame decimate(const Frame& f, int step);

// [x, y, z, qw, qx, qy, qz] <-> pose. The quaternion must be finite and of norm within 1e-3 of
// 1 (it is then normalised); otherwise SceneError naming `where`.
Eigen::Isometry3d pose_from_vector(const std::vector<double>& v, const std::string& where);
std::vector<double> pose_to_vector(const Eigen::Isometry3d& p);

}  // namespace mcpl::scene
