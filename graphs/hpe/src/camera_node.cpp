// A camera node's work on one image (mcpl/hpe/camera_node.hpp).
#include "mcpl/hpe/camera_node.hpp"

#include <algorithm>

namespace mcpl::hpe {

CameraNode::CameraNode(CameraNodeOptions o) : o_(o), detector_(dnn::centernet_path(), o.detector), pose_(dnn::movenet_path(o.thunder)) {}

multiview::Skeleton2d pose_in_box(dnn::MoveNet& pose, const cv::Mat& bgr, const cv::Rect2f& box, float margin) {
  multiview::Skeleton2d s;
  s.box = Eigen::Vector4d(box.x, box.y, box.x + box.width, box.y + box.height);
  const float side = std::max(box.width, box.height) * (1 + 2 * margin);
  const cv::Point2f c(box.x + box.width / 2, box.y + box.height / 2);
  const cv::Rect sq(static_cast<int>(c.x - side / 2), static_cast<int>(c.y - side / 2), static_cast<int>(side), static_cast<int>(side));
  const cv::Rect in = sq & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (in.area() <= 0) return s;
  cv::Mat crop(sq.height, sq.width, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr(in).copyTo(crop(cv::Rect(in.x - sq.x, in.y - sq.y, in.width, in.height)));
  const dnn::Pose2d k = pose.forward(crop);
  for (int j = 0; j < multiview::kJoints; ++j) {
    const dnn::PoseKeypoint& q = k[static_cast<std::size_t>(j)];
    const Eigen::Vector2d px(q.x + static_cast<float>(sq.x), q.y + static_cast<float>(sq.y));
    if (px.x() < 0 || px.y() < 0 || px.x() >= bgr.cols || px.y() >= bgr.rows) continue;
    s.joints[static_cast<std::size_t>(j)] = {px, q.score};
  }
  return s;
}

std::vector<multiview::Skeleton2d> CameraNode::people(const cv::Mat& bgr) {
  std::vector<multiview::Skeleton2d> out;
  for (const dnn::PersonBox& p : detector_.detect(bgr)) {
    const cv::Rect2f in = p.box & cv::Rect2f(0, 0, static_cast<float>(bgr.cols), static_cast<float>(bgr.rows));
    if (in.area() <= 0) continue;
    out.push_back(pose_in_box(pose_, bgr, p.box, o_.margin));
  }
  return out;
}

}  // namespace mcpl::hpe
