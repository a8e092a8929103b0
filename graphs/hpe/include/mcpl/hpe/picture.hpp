#pragma once
// The master's result as a picture: the triangulated people reprojected into cameras' images
// (lens distortion applied), one colour per person id, bones of the COCO skeleton, side by side,
// each panel named; with the camera's own 2D detections faint beneath, when given, so that
// the reprojection can be checked against what the camera saw.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mcpl/multiview/camera.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::hpe {

struct PicturePanel {
  const multiview::Camera* camera = nullptr;
  cv::Mat image;                                // the camera's frame (BGR)
  std::vector<multiview::Skeleton2d> detected;  // its own 2D skeletons (may be empty)
};

// People: their joints in mm (none: missing) and ids. Panels are scaled to `height` px each.
// `drawn`, when given, counts the joints that landed inside a panel's image.
cv::Mat skeleton_picture(const std::vector<PicturePanel>& panels, const std::vector<multiview::Person3d>& people, const std::vector<int>& ids,
                         const std::string& title, int height = 540, int* drawn = nullptr);

// The COCO-17 bones (pairs of joint indices).
const std::vector<std::pair<int, int>>& coco_bones();

}  // namespace mcpl::hpe
