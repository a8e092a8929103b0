#pragma once
// Recorded 2D detections, one JSON file per camera and frame (what a camera node publishes):
//   {"camera": "00_03", "frame": 12, "stamp": 0.48,
//    "people": [{"keypoints": [[x, y, conf], ... 17, COCO order], "box": [x0, y0, x1, y1]}]}
// pixels in the distorted image, the stamp in seconds (the frame's capture time). A file that
// is not of this form stops the reading with the file named; a keypoint that is not finite, or
// outside its camera's image, is dropped (confidence 0) and counted; a camera the calibration
// does not have stops the reading.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcpl/multiview/camera.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::hpe {

class DetectionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Detection {
  std::string camera;
  int camera_index = -1;  // into the calibration
  long frame = 0;
  double stamp = 0;
  std::vector<multiview::Skeleton2d> people;
  std::string file;
};

struct DetectionSet {
  std::map<long, std::vector<Detection>> frames;  // by frame number
  std::size_t files = 0;
  std::size_t keypoints_dropped = 0;  // not finite, or outside the image
};

// One file's text (the file name for messages). Throws DetectionError.
Detection parse_detection(const std::string& text, const std::string& file, const std::vector<multiview::Camera>& cameras, std::size_t& dropped);

// Every *.json file of the folder (sorted by name).
DetectionSet read_detections(const std::filesystem::path& dir, const std::vector<multiview::Camera>& cameras);

// The JSON of a detection (for camera nodes writing what they publish).
std::string detection_json(const Detection& d);

}  // namespace mcpl::hpe
