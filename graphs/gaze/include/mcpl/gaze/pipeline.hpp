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
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/dnn/backbone.hpp"
#include "mcpl/gaze/gaze_file.hpp"
#include "mcpl/gaze/kernels.hpp"
#include "mcpl/runtime.hpp"
#include "mcpl/vision/gaze_alignment.hpp"
#include "mcpl/vision/proposals.hpp"

namespace mcpl::gaze {

struct PipelineOptions {
  std::filesystem::path video;  // a video file or a folder of images (sorted by name)
  std::filesystem::path gaze;   // the gaze CSV (gaze_file.hpp)
  double bandwidth_px = 1.0;    // the KDE's h (the paper's 1)
  bool reject_outliers = true;  // the clustering before the KDE
  // Also the KDE of every aligned point (the paper's estimate), into FrameResult::gaze_all, so
  // that one run compares both (mcpl gaze eval).
  bool also_without_rejection = false;
  double cluster_radius_px = 25.0;
  // The numbers of the noise reduction and the proposals (kernels.hpp): fixed is the lowered
  // design's format, whose C simulation gives the same bits (mcpl lower --graph gaze).
  KernelNumeric numeric = KernelNumeric::double_;
  // Called by the proposals process for every frame with what its two kernels read and wrote
  // (mcpl lower's recording); from several threads at once only if proposals is replicated.
  std::function<void(long frame, const Points<double>& in, const Result<double>& out)> record_kernels;
  vision::AlignmentOptions alignment;
  // Recognition: the backbone's ONNX file and our head's weights (both, or neither).
  std::filesystem::path backbone, weights;
  int max_frames = 0;  // 0: all
  // Frames fed at this rate, as a camera gives them (0: as fast as they can be read). The source
  // waits by yielding to every runnable stage, so the wait never takes a thread from the work.
  double pace_fps = 0;
  // Of the streams between stages: 1 keeps one frame in flight per stage, which is what holds
  // the latency when frames come at a camera's rate (docs/gaze.md: at 2 the scheduler starts new
  // frames' reads and alignments before it finishes the old frames' recognition).
  std::size_t depth = 1;
  // Copies of a stage (mcpl gaze balance): any of replicable_stages(), behind an order-keeping
  // distribute / collect pair, so the results do not change.
  std::map<std::string, std::size_t> replicas;
  // Called by the sink after every `progress_every` frames (and never when empty): frames done
  // and seconds since the first frame reached it.
  std::function<void(std::size_t frames, double seconds)> progress;
  std::size_t progress_every = 25;
};

// What the pipeline says about one frame.
struct FrameResult {
  long frame = 0;
  std::optional<std::pair<int, int>> gaze;  // the estimate, in the frame's pixels
  std::optional<std::pair<int, int>> gaze_all;  // the KDE of every point (also_without_rejection)
  int points_used = 0, points_rejected = 0;
  // The aligned gaze points in this frame: those the KDE used, and those the rejection dropped.
  std::vector<std::pair<double, double>> points, dropped_points;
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
  double ms_sift = 0, ms_match = 0, ms_homography = 0, ms_project = 0;  // inside the alignment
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

// The stages that map each frame on its own (no state across frames), so can be replicated:
// noise_reduction, proposals, backbone, reduction_layer, roi_heads, mil_aggregation. The
// source, the alignment (it keeps the previous frames) and the sink cannot.
const std::vector<std::string>& replicable_stages();

// Throws std::runtime_error naming the file when the video cannot be opened, and GazeFileError
// for a bad gaze file, before the graph is built.
Graph build_gaze_graph(const PipelineOptions& o, PipelineResult& out);

// The frame with what the pipeline made of it drawn over: the aligned gaze points (kept green,
// rejected red), the KDE estimate, the crop, the 9 proposals and the chosen box with its class
// and probability. `image` is the frame as read.
cv::Mat draw_frame(const cv::Mat& image, const FrameResult& r, const std::vector<std::string>& classes);
// Reads frame `index` of a video or image folder again (for the picture). Throws naming the file.
cv::Mat read_frame(const std::filesystem::path& video, long index);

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
