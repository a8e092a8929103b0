#pragma once
// How far the gaze estimate lands from the true target (`mcpl gaze eval`): per method (ours: the
// KDE after the outlier rejection; the paper's: the KDE of every aligned point; the last
// fixation), the median and 95th percentile distance over the frames that have a truth row.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "mcpl/gaze/pipeline.hpp"

namespace mcpl::gaze {

struct TruthRow {
  double x = 0, y = 0;  // the true gaze target
  std::string cls;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the target's box
};

// truth.csv: `frame,x,y,class,x0,y0,x1,y1`. Throws GazeFileError naming the file and line.
std::map<long, TruthRow> read_truth_csv(const std::filesystem::path& file);

struct GazeErrors {
  std::size_t frames = 0;       // with a truth row and an estimate
  std::size_t no_estimate = 0;  // with a truth row and no estimate
  double median_px = 0, p95_px = 0;
};

struct GazeEvaluation {
  GazeErrors ours, paper, last_fixation;
  std::size_t frames = 0;  // evaluated (a truth row, not skipped)
};

// Runs the pipeline twice (with and without the rejection) on the 2 threads given.
// Frames before `skip` are not counted (the wearer exploring before finding the target).
GazeEvaluation evaluate_gaze(const PipelineOptions& o, const std::filesystem::path& truth, int threads, long skip = 0);

}  // namespace mcpl::gaze
