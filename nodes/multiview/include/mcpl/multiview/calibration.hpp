#pragma once
// Calibration files, in the two formats the pipeline meets:
//   CMU Panoptic: {"cameras": [{"name", "type", "resolution": [w, h], "K": 3x3, "distCoef": [k1,
//     k2, p1, p2, k3], "R": 3x3, "t": 3x1}]}, t in centimetres;
//   the seed's own: {"<camera name>": {"intrinsic": 3x3, "extrinsic": 4x4 [R | t], "distortion":
//     [k1, k2, p1, p2, k3], "resolution": [w, h] (optional)}}, t in metres (ROS's unit).
// Either is read into Cameras in millimetres. A camera that cannot be used (camera_problem) or a
// field that is missing or malformed stops the reading with the file and the camera named.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcpl/multiview/camera.hpp"

namespace mcpl::multiview {

class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CalibrationOptions {
  // Millimetres per unit of the file's translations (0: the format's own, 10 for Panoptic's
  // centimetres and 1000 for the seed's metres).
  double mm_per_unit = 0;
  // Panoptic files hold VGA, HD and Kinect cameras: keep this type only ("" keeps all).
  std::string type = "hd";
};

std::vector<Camera> read_calibration(const std::filesystem::path& file, const CalibrationOptions& o = {});

// The seed's format, for a calibration to hand to ROS 2 nodes (t in metres).
std::string seed_calibration_json(const std::vector<Camera>& cameras);

// The camera of that name, or nullptr.
const Camera* find_camera(const std::vector<Camera>& cameras, const std::string& name);

}  // namespace mcpl::multiview
