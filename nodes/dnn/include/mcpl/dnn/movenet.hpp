#pragma once
// MoveNet (lightning, 192 x 192; thunder, 256 x 256), single-person 2D pose, through OpenCV DNN
// from the ONNX files scripts/models.sh converts: the network up to its four heads, and the
// decoding the original graph does after them, here in C++ (decode_movenet):
//   the person centre: the arg-max of the centre heatmap weighted by 1 / (d + 1.8), d the
//   distance in cells from the map's centre (so the person in the middle of the crop wins);
//   per keypoint, its regressed position from that centre, then the arg-max of its heatmap
//   weighted by 1 / (d + 1.8), d the distance from the regressed position; its score is the
//   heatmap there and its position the cell plus the offset head's sub-cell offset.
#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

namespace mcpl::dnn {

constexpr int kPoseKeypoints = 17;  // COCO order

struct PoseKeypoint {
  float x = 0, y = 0;  // pixels of the crop
  float score = 0;
};
using Pose2d = std::array<PoseKeypoint, kPoseKeypoints>;

// The four heads, channels first, each map `side` x `side` cells: heat (17), centre (1),
// regress (34: y then x per keypoint, in cells from the centre), offset (34: y then x, in cells).
struct MoveNetHeads {
  int side = 0;
  std::vector<float> heat, centre, regress, offset;
};

// The keypoints in [0, 1] of the crop's height and width (x, y), with their scores.
Pose2d decode_movenet(const MoveNetHeads& h);

class MoveNet {
 public:
  // `input_side` 0: 192 for a file named *lightning*, 256 for *thunder*. Throws
  // std::runtime_error naming the file if it does not load or does not give the four heads.
  explicit MoveNet(const std::filesystem::path& onnx, int input_side = 0);
  ~MoveNet();
  MoveNet(MoveNet&&) noexcept;
  MoveNet& operator=(MoveNet&&) noexcept;

  // A BGR crop (any size; resized to the input side, so give it the person's square box).
  Pose2d forward(const cv::Mat& bgr);
  // The heads for an input blob [1, 3, S, S] of RGB values 0 to 255 (what forward feeds).
  MoveNetHeads heads(const cv::Mat& blob);
  int input_side() const { return side_; }

 private:
  struct Net;
  std::unique_ptr<Net> net_;
  std::filesystem::path path_;
  int side_ = 0;
};

// The converted files (scripts/models.sh): models_dir()/movenet-lightning.onnx, -thunder.onnx.
std::filesystem::path movenet_path(bool thunder);

}  // namespace mcpl::dnn
