// The master's people reprojected into cameras' images (mcpl/hpe/picture.hpp).
#include "mcpl/hpe/picture.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace mcpl::hpe {

namespace {

cv::Scalar person_colour(int id) {
  static const cv::Scalar c[] = {{60, 60, 230}, {60, 200, 60}, {230, 120, 40}, {40, 200, 230}, {200, 60, 200}, {230, 230, 60}, {120, 60, 200}, {60, 140, 255}};
  return c[static_cast<std::size_t>(std::max(id, 0)) % (sizeof c / sizeof c[0])];
}

}  // namespace

const std::vector<std::pair<int, int>>& coco_bones() {
  static const std::vector<std::pair<int, int>> b = {{0, 1},  {0, 2},   {1, 3},   {2, 4},   {5, 6},   {5, 7},   {7, 9},  {6, 8},  {8, 10},
                                                     {5, 11}, {6, 12}, {11, 12}, {11, 13}, {13, 15}, {12, 14}, {14, 16}};
  return b;
}

cv::Mat skeleton_picture(const std::vector<PicturePanel>& panels, const std::vector<multiview::Person3d>& people, const std::vector<int>& ids,
                         const std::string& title, int height, int* drawn_joints) {
  std::vector<cv::Mat> drawn;
  if (drawn_joints) *drawn_joints = 0;
  for (const PicturePanel& p : panels) {
    if (p.image.empty() || !p.camera) continue;
    const double s = static_cast<double>(height) / p.image.rows;
    cv::Mat img;
    cv::resize(p.image, img, cv::Size(static_cast<int>(p.image.cols * s), height), 0, 0, cv::INTER_AREA);
    img = img * 0.75;  // darker, so that the skeletons stand out
    const auto at = [s](const Eigen::Vector2d& px) { return cv::Point(static_cast<int>(px.x() * s), static_cast<int>(px.y() * s)); };
    // The camera's own detections, thin and grey.
    for (const multiview::Skeleton2d& d : p.detected)
      for (const auto& [a, b] : coco_bones()) {
        const auto& ka = d.joints[static_cast<std::size_t>(a)];
        const auto& kb = d.joints[static_cast<std::size_t>(b)];
        if (ka.confidence > 0.3 && kb.confidence > 0.3) cv::line(img, at(ka.pixel), at(kb.pixel), cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
      }
    // The triangulated people, reprojected.
    for (std::size_t i = 0; i < people.size(); ++i) {
      const int id = i < ids.size() ? ids[i] : static_cast<int>(i);
      const cv::Scalar col = person_colour(id);
      std::array<std::optional<Eigen::Vector2d>, multiview::kJoints> px;
      for (int j = 0; j < multiview::kJoints; ++j)
        if (const auto& x = people[i].joints[static_cast<std::size_t>(j)]) px[static_cast<std::size_t>(j)] = p.camera->project(*x);
      for (const auto& [a, b] : coco_bones())
        if (px[static_cast<std::size_t>(a)] && px[static_cast<std::size_t>(b)])
          cv::line(img, at(*px[static_cast<std::size_t>(a)]), at(*px[static_cast<std::size_t>(b)]), col, 3, cv::LINE_AA);
      std::optional<cv::Point> label;
      for (const auto& q : px)
        if (q) {
          if (drawn_joints && q->x() >= 0 && q->y() >= 0 && q->x() < p.image.cols && q->y() < p.image.rows) ++*drawn_joints;
          cv::circle(img, at(*q), 4, col, cv::FILLED, cv::LINE_AA);
          if (!label || at(*q).y < label->y) label = at(*q);
        }
      char tag[16];
      std::snprintf(tag, sizeof tag, "#%d", id);
      if (label) cv::putText(img, tag, *label + cv::Point(6, -8), cv::FONT_HERSHEY_SIMPLEX, 0.6, col, 2, cv::LINE_AA);
    }
    cv::putText(img, p.camera->name, cv::Point(10, 28), cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    drawn.push_back(img);
  }
  if (drawn.empty()) return {};
  cv::Mat row;
  cv::hconcat(drawn, row);
  cv::Mat out(row.rows + 40, row.cols, CV_8UC3, cv::Scalar(30, 30, 30));
  row.copyTo(out(cv::Rect(0, 40, row.cols, row.rows)));
  cv::putText(out, title, cv::Point(10, 28), cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  return out;
}

}  // namespace mcpl::hpe
