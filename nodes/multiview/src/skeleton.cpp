// COCO-17 names and limbs (mcpl/multiview/skeleton.hpp).
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::multiview {

const std::array<const char*, kJoints>& joint_names() {
  static const std::array<const char*, kJoints> names = {"nose",         "left_eye",   "right_eye",   "left_ear",  "right_ear",  "left_shoulder",
                                                         "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
                                                         "right_hip",    "left_knee",  "right_knee",  "left_ankle", "right_ankle"};
  return names;
}

const std::vector<std::pair<int, int>>& limbs() {
  static const std::vector<std::pair<int, int>> l = {{0, 1}, {0, 2}, {1, 3}, {2, 4}, {5, 6}, {5, 7}, {7, 9}, {6, 8},
                                                     {8, 10}, {5, 11}, {6, 12}, {11, 12}, {11, 13}, {13, 15}, {12, 14}, {14, 16}};
  return l;
}

}  // namespace mcpl::multiview
