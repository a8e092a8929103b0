#pragma once
// The gaze pipeline as a graph of the runtime (the second seed paper's Fig. 2), one process per
// module so that frames pipeline: frame source -> gaze point alignment -> noise reduction (the
// outlier clustering and the KDE peak) -> crop and proposals -> sink. The recognition stage (the
// CNN on the crop and the 9 boxes) joins between proposals and sink when a backbone is given.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/gaze/gaze_file.hpp"
#include "mcpl/runtime.hpp"
#include "mcpl/vision/gaze_alignment.hpp"
#include "mcpl/vision/proposals.hpp"

namespace mcpl::gaze {

struct PipelineOptions {
  std::filesystem::path video;  // a video file or a folder of images (sorted by name)
  std::filesystem::path gaze;   // the gaze CSV (gaze_file.hpp)
  double bandwidth_px = 1.0;    // the KDE's h (the paper's 1)
  bool reject_outliers = true;  // the clustering before the KDE
  double cluster_radius_px = 25.0;
  vision::AlignmentOptions alignment;
  int max_frames = 0;  // 0: all
  std::size_t depth = 2;  // of the streams between stages
  // Called by the sink after every `progress_every` frames (and never when empty): frames done
  // and seconds since the first frame reached it.
  std::function<void(std::size_t frames, double seconds)> progress;
  std::size_t progress_every = 25;
};

// What the pipeline says about one frame.
struct FrameResult {
  long frame = 0;
  std::optional<std::pair<int, int>> gaze;  // the estimate, in the frame's pixels
  int points_used = 0, points_rejected = 0;
  bool restarted = false;       // the alignment's window restarted at this frame
  std::string why;              // ... and why
  bool fixation = false;        // the frame had a fixation inside it
  vision::PixelBox crop{0, 0, 0, 0};
  std::vector<vision::PixelBox> boxes;  // in the crop's pixels
  // Milliseconds per stage (its work on this frame), and from the source's read to the sink.
  double ms_read = 0, ms_align = 0, ms_kde = 0, ms_propose = 0, ms_latency = 0;
  std::chrono::steady_clock::time_point read_at{};  // when the source read the frame
};

struct PipelineResult {
  std::vector<FrameResult> frames;
  std::size_t gaze_outside = 0;  // fixations outside the frame (no fixation)
  std::size_t gaze_beyond = 0;   // rows of the gaze file beyond the frames read (the video, or --frames)
  int width = 0, height = 0;
};

// Throws std::runtime_error naming the file when the video cannot be opened, and GazeFileError
// for a bad gaze file, before the graph is built.
Graph build_gaze_graph(const PipelineOptions& o, PipelineResult& out);

// One JSON line of a frame (frame, gaze, points_used, points_rejected, box of the proposals'
// crop, ms per stage).
std::string frame_json(const FrameResult& r);

}  // namespace mcpl::gaze
