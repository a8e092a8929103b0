#pragma once
// A person's keypoints carried from one frame to a later one by optical flow, so that the pose
// network need not run on every person on every frame (the camera graph's --pose-every).
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::hpe {

struct KeypointTrackOptions {
  int window = 21;        // Lucas-Kanade's window, pixels
  int levels = 3;         // pyramid levels above the image
  float max_fb_px = 2;    // forward-backward disagreement beyond which a keypoint is lost
  float min_score = 0.3f; // a keypoint this sure counts as one the person has
  int min_joints = 5;     // a person keeps fewer sure keypoints than this: lost
};

// Each person's keypoints moved from `prev` to `next` (8-bit grey images of one size) by
// pyramidal Lucas-Kanade, checked by flowing back: a keypoint the flow cannot follow both ways
// within max_fb_px gets confidence 0, the others keep the network's confidence, and the box
// moves by the median of the sure keypoints' motion. A person who keeps fewer than min_joints
// sure keypoints, or fewer than half of those they had, is lost (nullopt): the network should
// see them again. One flow computation for all the people.
std::vector<std::optional<multiview::Skeleton2d>> track_keypoints(const cv::Mat& prev, const cv::Mat& next,
                                                                  const std::vector<multiview::Skeleton2d>& people,
                                                                  const KeypointTrackOptions& o = {});

}  // namespace mcpl::hpe
