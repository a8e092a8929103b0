// Keypoints carried by optical flow (mcpl/hpe/keypoint_tracker.hpp).
#include "mcpl/hpe/keypoint_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/video/tracking.hpp>

namespace mcpl::hpe {

std::vector<std::optional<multiview::Skeleton2d>> track_keypoints(const cv::Mat& prev, const cv::Mat& next,
                                                                  const std::vector<multiview::Skeleton2d>& people,
                                                                  const KeypointTrackOptions& o) {
  if (prev.type() != CV_8UC1 || next.type() != CV_8UC1 || prev.size() != next.size())
    throw std::invalid_argument("track_keypoints: two 8-bit grey images of one size");
  std::vector<std::optional<multiview::Skeleton2d>> out(people.size());
  // Every keypoint with any confidence is flowed (a weak one may be the only view of a joint);
  // only the sure ones decide whether the person is kept.
  std::vector<cv::Point2f> from;
  std::vector<std::pair<std::size_t, std::size_t>> owner;  // (person, joint) of each point
  for (std::size_t p = 0; p < people.size(); ++p)
    for (std::size_t j = 0; j < people[p].joints.size(); ++j) {
      const multiview::Keypoint& k = people[p].joints[j];
      if (k.confidence <= 0) continue;
      from.emplace_back(static_cast<float>(k.pixel.x()), static_cast<float>(k.pixel.y()));
      owner.emplace_back(p, j);
    }
  if (from.empty()) return out;
  std::vector<cv::Point2f> to, back;
  std::vector<unsigned char> ok, ok_back;
  std::vector<float> err;
  const cv::Size win(o.window, o.window);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(prev, next, from, to, ok, err, win, o.levels, stop);
  cv::calcOpticalFlowPyrLK(next, prev, to, back, ok_back, err, win, o.levels, stop);

  std::vector<multiview::Skeleton2d> moved(people);
  std::vector<int> had(people.size(), 0), kept(people.size(), 0);
  std::vector<std::vector<float>> dx(people.size()), dy(people.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    const auto [p, j] = owner[i];
    multiview::Keypoint& k = moved[p].joints[j];
    const bool sure = k.confidence >= o.min_score;
    had[p] += sure ? 1 : 0;
    const cv::Point2f d = back[i] - from[i];
    const bool inside = to[i].x >= 0 && to[i].y >= 0 && to[i].x < static_cast<float>(next.cols) && to[i].y < static_cast<float>(next.rows);
    if (!ok[i] || !ok_back[i] || !inside || std::hypot(d.x, d.y) > o.max_fb_px) {
      k = {};
      continue;
    }
    k.pixel = Eigen::Vector2d(to[i].x, to[i].y);
    if (sure) {
      ++kept[p];
      dx[p].push_back(to[i].x - from[i].x);
      dy[p].push_back(to[i].y - from[i].y);
    }
  }
  for (std::size_t p = 0; p < people.size(); ++p) {
    if (kept[p] < o.min_joints || 2 * kept[p] < had[p]) continue;
    const auto median = [](std::vector<float>& v) {
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return static_cast<double>(v[v.size() / 2]);
    };
    const double mx = median(dx[p]), my = median(dy[p]);
    moved[p].box += Eigen::Vector4d(mx, my, mx, my);
    out[p] = std::move(moved[p]);
  }
  return out;
}

}  // namespace mcpl::hpe
