#pragma once
// Which skeletons, seen by different cameras, are the same person (the seed used only the first
// skeleton of each camera). Two skeletons in two cameras are compared by the symmetric epipolar
// distance of their joints (pixels, the median over the joints both see with confidence); the
// pairs closer than a threshold are merged greedily, closest first, into groups that hold at
// most one skeleton per camera and whose members all agree with each other. A group of two or
// more views is a person; a skeleton no other camera agrees with cannot be triangulated and is
// counted as unmatched.
#include <utility>
#include <vector>

#include "mcpl/multiview/camera.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::multiview {

struct AssociationOptions {
  double epipolar_px = 30;     // two skeletons agree when their median joint distance is below this
  double min_confidence = 0.3; // joints compared
  int min_joints = 4;          // joints both must see for a comparison
};

// The skeletons of one camera at one instant.
struct CameraView {
  int camera = 0;  // index into the cameras
  std::vector<Skeleton2d> people;
};

struct Association {
  // Per person: (index into the views, index of the skeleton in that view).
  std::vector<std::vector<std::pair<int, int>>> groups;
  int unmatched = 0;  // skeletons in no group of two or more
};

// The symmetric epipolar distance (pixels, median over shared joints) of two skeletons; negative
// when fewer than min_joints joints can be compared.
double epipolar_distance(const Camera& a, const Skeleton2d& sa, const Camera& b, const Skeleton2d& sb, const AssociationOptions& o = {});

Association associate(const std::vector<Camera>& cameras, const std::vector<CameraView>& views, const AssociationOptions& o = {});

}  // namespace mcpl::multiview
