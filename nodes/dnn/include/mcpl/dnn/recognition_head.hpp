#pragma once
// The gaze-driven recognition after the backbone (the second seed paper's Fig. 5 and Eqs. 1-3):
//   reduction layer  a 1x1 convolution from the backbone's C channels to CH (Eq. 1);
//   ROI heads        per box, RoI-align of the reduced map into P x P bins, a hidden layer
//                    with ReLU and a classifier over the classes plus a rejection class (the
//                    box head of Faster R-CNN, narrowed so that the weights stay small);
//   MIL aggregation  the frame's score per class, (1 / gamma) log sum_b exp(gamma y(b, c))
//                    (Eq. 3), then softmax into probabilities.
// The weights are ours, trained by `mcpl gaze train` (head_training.hpp), in a file of our own
// format (a text header, then float32 arrays).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mcpl/dnn/backbone.hpp"

namespace mcpl::dnn {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A bad weights file: names it and what is wrong.
class HeadFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HeadWeights {
  int in_channels = 0;   // the backbone's C
  int channels = 0;      // the reduction layer's CH
  int bins = 3;          // RoI-align's P (P x P bins per box)
  int sampling = 2;      // samples per bin and axis
  int hidden = 64;
  float gamma = 3.0f;    // Eq. 3's open parameter
  std::vector<std::string> classes;  // the object classes; the rejection class comes after them
  std::string backbone;  // the backbone's file name it was trained on (informative)
  int input_side = 224;  // the backbone's input side it was trained with
  // The backbone's preprocessing it was trained with (BackboneOptions::scale and mean): the
  // features, and so the weights, depend on it. Files without them were made at 1/255, 0.
  double input_scale = 1.0;
  double input_mean[3] = {0, 0, 0};
  RowMatrix reduce_w;    // CH x C
  Eigen::VectorXf reduce_b;  // CH
  RowMatrix fc1_w;       // hidden x (P P CH), the input ordered bin-major, channel-minor
  Eigen::VectorXf fc1_b;
  RowMatrix fc2_w;       // (classes + 1) x hidden
  Eigen::VectorXf fc2_b;
  std::string trained;   // how they were made (the command, the data, the figures)

  int outputs() const { return static_cast<int>(classes.size()) + 1; }
  int rejection() const { return static_cast<int>(classes.size()); }
  // Initialised at random (He), for training.
  static HeadWeights random(int in_channels, int channels, int hidden, int bins, std::vector<std::string> classes, unsigned seed);
};

void save_head(const std::filesystem::path& file, const HeadWeights& w);  // atomic (temp + rename)
HeadWeights load_head(const std::filesystem::path& file);                // throws HeadFileError

// A box in the backbone input's pixels (the crop resized to input_side): x0, y0, x1, y1.
struct Box {
  float x0, y0, x1, y1;
};

// RoI-align (the half-pixel-aligned form) of one box on a map: P x P bins, each the mean of
// S x S bilinear samples; `scale` maps input pixels to map cells. Writes P P C floats, bin-major.
void roi_align(const FeatureMap& map, const Box& box, int bins, int sampling, float scale, float* out);

// Eq. 1 on every cell of the map.
FeatureMap reduce(const HeadWeights& w, const FeatureMap& backbone);

// y(b, c) for each box (rows) and class (columns, the rejection class last), from the reduced map.
RowMatrix roi_heads(const HeadWeights& w, const FeatureMap& reduced, const std::vector<Box>& boxes);
// The same from boxes already pooled on the backbone's map (P P C floats each): the reduction
// is linear and RoI-align's weights sum to one, so pooling first gives the same scores; the
// training uses it: 81 pooled cells per crop go through the reduction instead of the map's 361.
RowMatrix roi_heads_pooled(const HeadWeights& w, const RowMatrix& pooled_backbone);

struct Recognition {
  std::vector<float> frame_scores;   // Eq. 3, per class
  std::vector<float> probabilities;  // softmax of them
  int cls = -1;                      // the most probable class (rejection() when rejected)
  int box = -1;                      // the box that scores that class highest
};
Recognition mil(const RowMatrix& box_scores, float gamma);

}  // namespace mcpl::dnn
