// A camera node's work on one image (mcpl/hpe/camera_node.hpp).
#include "mcpl/hpe/camera_node.hpp"

#include <algorithm>

namespace mcpl::hpe {

CameraNode::CameraNode(CameraNodeOptions o) : o_(o), detector_(dnn::centernet_path(), o.detector), pose_(dnn::movenet_path(o.thunder)) {}

std::vector<multiview::Skeleton2d> CameraNode::people(const cv::Mat& bgr) {
  std::vector<multiview::Skeleton2d> out;
  for (const dnn::PersonBox& p : detector_.detect(bgr)) {
    // The square around the box, the part outside the image black (as MoveNet saw its training).
    const float side = std::max(p.box.width, p.box.height) * (1 + 2 * o_.margin);
    const cv::Point2f c(p.box.x + p.box.width / 2, p.box.y + p.box.height / 2);
    const cv::Rect sq(static_cast<int>(c.x - side / 2), static_cast<int>(c.y - side / 2), static_cast<int>(side), static_cast<int>(side));
    const cv::Rect in = sq & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (in.area() <= 0) continue;
    cv::Mat crop(sq.height, sq.width, CV_8UC3, cv::Scalar(0, 0, 0));
    bgr(in).copyTo(crop(cv::Rect(in.x - sq.x, in.y - sq.y, in.width, in.height)));
    const dnn::Pose2d k = pose_.forward(crop);
    multiview::Skeleton2d s;
    for (int j = 0; j < multiview::kJoints; ++j) {
      const dnn::PoseKeypoint& q = k[static_cast<std::size_t>(j)];
      const Eigen::Vector2d px(q.x + static_cast<float>(sq.x), q.y + static_cast<float>(sq.y));
      // A keypoint in the black margin outside the image is not an observation.
      if (px.x() < 0 || px.y() < 0 || px.x() >= bgr.cols || px.y() >= bgr.rows) continue;
      s.joints[static_cast<std::size_t>(j)] = {px, q.score};
    }
    s.box = Eigen::Vector4d(p.box.x, p.box.y, p.box.x + p.box.width, p.box.y + p.box.height);
    out.push_back(s);
  }
  return out;
}

}  // namespace mcpl::hpe
