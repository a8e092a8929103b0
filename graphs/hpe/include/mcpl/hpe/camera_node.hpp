#pragma once
// A camera node's work on one image: the people found by the detector (CenterNet), each box made
// square with a margin, MoveNet on each crop, the keypoints back in the image's pixels. The
// camera node as a graph of the runtime (camera_graph.hpp) is made of the same two steps.
#include <vector>

#include <opencv2/core.hpp>

#include "mcpl/dnn/movenet.hpp"
#include "mcpl/dnn/person_detector.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::hpe {

struct CameraNodeOptions {
  bool thunder = false;   // MoveNet thunder (256) instead of lightning (192)
  float margin = 0.15f;   // of the box's longer side, around it
  dnn::PersonDetectorOptions detector;
};

// MoveNet on the square around `box` (its longer side plus `margin` of it on each side; the part
// outside the image black, as MoveNet saw its training), the keypoints back in the image's
// pixels; a keypoint that lands outside the image is not an observation (confidence 0).
multiview::Skeleton2d pose_in_box(dnn::MoveNet& pose, const cv::Mat& bgr, const cv::Rect2f& box, float margin);

class CameraNode {
 public:
  explicit CameraNode(CameraNodeOptions o = {});
  std::vector<multiview::Skeleton2d> people(const cv::Mat& bgr);

 private:
  CameraNodeOptions o_;
  dnn::PersonDetector detector_;
  dnn::MoveNet pose_;
};

}  // namespace mcpl::hpe
