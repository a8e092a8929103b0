#pragma once
// Training the reduction layer and the ROI heads (recognition_head.hpp) with the backbone fixed:
// each sample is one crop's 9 proposals pooled on the backbone's map and the frame's label (a
// class, or the rejection class for a crop on no object). The loss is the cross-entropy of the
// MIL-aggregated softmax (Eq. 3) and, where the sample knows its object's box, a second term on
// the boxes: the frame's label alone lets any box score highest, and features that know the
// object well make that a small box inside it, while the paper takes the best-scored box as the
// object's place. Eq. 3's log-sum-exp weighs the boxes by softmax_b(gamma y(b, c)); the second
// term is that weighting's cross-entropy against the proposal that overlaps the object most, so
// the best-scored box becomes the best-fitting one. Mini-batch Adam with weight decay, the
// gradients written out by hand (every layer is linear, ReLU, log-sum-exp or softmax).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mcpl/dnn/recognition_head.hpp"

namespace mcpl::dnn {

struct TrainingSample {
  RowMatrix pooled;  // boxes x (P P C): roi_align of each box on the backbone's map
  int label = 0;     // 0 .. classes - 1, or classes for the rejection class
  // Per box, its IoU with the object's true box; empty when there is no object (rejection) or
  // its box is not known: then only the frame's label trains.
  std::vector<float> iou;
};

struct TrainOptions {
  int channels = 128;  // CH
  int hidden = 64;
  int bins = 3, sampling = 2;
  float gamma = 3.0f;
  float box_weight = 1.0f;  // the box term's weight against the frame's (0: the frame's label only)
  int epochs = 30;  // the paper's
  int batch = 32;
  double learning_rate = 2e-3;
  double weight_decay = 1e-4;
  std::uint64_t seed = 1;
};

struct EpochStats {
  int epoch = 0;
  double loss = 0;      // mean cross-entropy over the training samples
  double accuracy = 0;  // mean over the classes of the per-class accuracy (the paper's average)
};

struct Evaluation {
  double loss = 0, accuracy = 0;   // as EpochStats
  double accuracy_std = 0;         // spread of the per-class accuracies
  double sample_accuracy = 0;      // fraction of samples right
  std::vector<double> per_class;   // accuracy per label (the rejection class last)
  // Over the samples with an object box: the mean IoU of the box the head scores highest for
  // the object's class, and of the best of the proposals (the most any choice could reach).
  double box_iou = 0, best_box_iou = 0;
};

// Trains from random weights. `on_epoch` sees every epoch's figures (progress).
HeadWeights train_head(const std::vector<TrainingSample>& samples, int in_channels, const std::vector<std::string>& classes,
                       const TrainOptions& o, const std::function<void(const EpochStats&)>& on_epoch = {});

// The mean loss over the samples and, when `gradient` is given, its gradient on every weight
// (in a HeadWeights of the same sizes; weight decay not included). What each training step
// uses, and what a finite-difference test checks.
double loss_and_gradient(const HeadWeights& w, const std::vector<TrainingSample>& samples, float box_weight, HeadWeights* gradient);

// The weights on labelled samples: loss and accuracies.
Evaluation evaluate_head(const HeadWeights& w, const std::vector<TrainingSample>& samples);

}  // namespace mcpl::dnn
