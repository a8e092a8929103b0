#pragma once
// The gaze pipeline as a graph of the runtime (the second seed paper's Fig. 2), one process per
// module so that frames pipeline: frame source -> gaze point alignment -> noise reduction (the
// outlier clustering and the KDE peak) -> crop and proposals -> backbone -> reduction layer ->
// ROI heads -> MIL aggregation -> sink. Without recognition weights the four recognition
// stages are left out and the proposals go straight to the sink.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/dnn/backbone.hpp"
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
  // Recognition: the backbone's ONNX file and our head's weights (both, or neither).
  std::filesystem::path backbone, weights;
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
  // Recognition (when it ran on this frame): the class index (classes.size() for the rejection
  // class), its probabilities and the chosen box in the frame's pixels.
  int cls = -1;
  std::vector<float> probabilities;
  vision::PixelBox box{0, 0, 0, 0};
  // Milliseconds per stage (its work on this frame), and from the source's read to the sink.
  double ms_read = 0, ms_align = 0, ms_kde = 0, ms_propose = 0, ms_backbone = 0, ms_reduce = 0, ms_roi = 0, ms_mil = 0, ms_latency = 0;
  std::chrono::steady_clock::time_point read_at{};  // when the source read the frame
};

struct PipelineResult {
  std::vector<FrameResult> frames;
  std::size_t gaze_outside = 0;  // fixations outside the frame (no fixation)
  std::size_t gaze_beyond = 0;   // rows of the gaze file beyond the frames read (the video, or --frames)
  int width = 0, height = 0;
  std::vector<std::string> classes;  // the recognition's, when it runs (the rejection class after them)
};

// Throws std::runtime_error naming the file when the video cannot be opened, and GazeFileError
// for a bad gaze file, before the graph is built.
Graph build_gaze_graph(const PipelineOptions& o, PipelineResult& out);

// One JSON line of a frame: frame, gaze, points_used, points_rejected, the crop and the
// proposals, box, class and probabilities (when recognition ran; class "none" is the rejection
// class), ms per stage.
std::string frame_json(const FrameResult& r, const std::vector<std::string>& classes = {});

// The committed weights of the recognition head for CH channels (data/gaze/heads/), made by
// `mcpl gaze train` (docs/gaze.md gives the command).
std::filesystem::path default_weights(int channels);

// The name the JSON and the reports give the rejection class.
inline const char* rejection_name() { return "none"; }

}  // namespace mcpl::gaze
