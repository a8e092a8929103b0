#pragma once
// How far the gaze estimate lands from the true target (`mcpl gaze eval`): per method (ours: the
// KDE after the outlier rejection; the paper's: the KDE of every aligned point; the last
// fixation), the median and 95th percentile distance over the frames that have a truth row.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/gaze/gaze_file.hpp"
#include "mcpl/gaze/pipeline.hpp"

namespace mcpl::gaze {

struct GazeErrors {
  std::size_t frames = 0;       // with a truth row and an estimate
  std::size_t no_estimate = 0;  // with a truth row and no estimate
  double median_px = 0, p95_px = 0;
};

// The recognition against the truth's class and box (when the pipeline ran it).
struct RecognitionScores {
  bool ran = false;
  std::size_t frames = 0;       // evaluated
  std::size_t correct = 0;      // the class of the truth
  std::size_t rejected = 0;     // the rejection class won
  std::size_t no_estimate = 0;  // no gaze estimate, so no recognition
  double accuracy = 0;          // correct / frames
  double mean_iou = 0;          // of the chosen box with the truth's box, over frames with a class
  double iou50 = 0;             // the share of those with IoU >= 0.5
  double best_iou = 0;          // the best of the 9 proposals' IoU on those frames: the most a choice could reach
  std::vector<std::size_t> confusion;  // truth-class-major, (classes + 1)^2, the rejection class last
  std::vector<std::string> classes;
};

struct GazeEvaluation {
  GazeErrors ours, paper, last_fixation;
  RecognitionScores recognition;
  std::size_t frames = 0;  // evaluated (a truth row, not skipped)
};

// Runs the pipeline once on the threads given, with the rejection, the paper's estimate beside
// it (PipelineOptions::also_without_rejection) and the recognition when o has weights.
// Frames before `skip` are not counted (the wearer exploring before finding the target).
GazeEvaluation evaluate_gaze(const PipelineOptions& o, const std::filesystem::path& truth, int threads, long skip = 0);

}  // namespace mcpl::gaze
