#pragma once
// Egocentric sequences with ground truth for the gaze pipeline (`mcpl gaze sequence`): a real
// photograph as the scene, real object photographs of several classes placed in it, a camera
// moving as a head does (known homographies: pan, small rotations, zoom, a little perspective),
// and the wearer's gaze: scattered exploration at the start, then fixations on the target with
// micro-saccades, a few saccades to distractors, and missing samples, as in the second seed
// paper's recordings (Tobii glasses, 25 fps).
//
// Written: frames/NNNNNN.jpg (the video, as an image folder), gaze.csv (frame,x,y),
// truth.csv (frame,x,y,class,x0,y0,x1,y1: the true gaze target and the target's box, in the
// frame's pixels), objects.csv (frame,class,x0,y0,x1,y1,target: every placed object's box),
// classes.txt, and sequence.json (the options and each frame's homography).
// The same options and seed give the same files.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mcpl::gazegen {

struct SequenceOptions {
  std::uint64_t seed = 1;
  int frames = 100;  // 4 s at 25 fps
  int width = 1280, height = 720;
  int fps = 25;
  int distractors = 3;                 // objects besides the target
  int exploration_frames = 12;         // scattered fixations before the wearer finds the target
  double micro_saccade_px = 3.0;       // the fixation's jitter (standard deviation)
  double saccade_rate = 0.04;          // per frame, a glance at a distractor (2 to 4 frames)
  double missing_rate = 0.05;          // per frame, no gaze sample
  std::filesystem::path media = "/usr/share/doc/opencv-doc/examples/data";  // Debian's opencv-doc
};

// The object classes the generator places, in label order (0 is the first).
const std::vector<std::string>& sequence_classes();

struct SequenceSummary {
  int frames = 0, with_gaze = 0, saccade_frames = 0, exploration_frames = 0;
  std::string target_class, scene;
};

// One object placed in the scene, as seen in a frame.
struct PlacedObject {
  int cls = 0;          // index into sequence_classes()
  cv::Rect2d box;       // the bounding box of its corners in the frame (may leave the frame)
  bool target = false;  // the one the wearer means to grasp
};

// One frame of a sequence, in memory.
struct GeneratedFrame {
  int index = 0;
  cv::Mat image;                       // BGR, width x height
  cv::Matx33d world_to_frame;          // the camera's homography
  cv::Point2d target;                  // the true gaze target in the frame
  std::optional<cv::Point2d> gaze;     // the wearer's gaze sample, when there is one
  bool exploring = false, saccade = false;
  std::vector<PlacedObject> objects;   // every placed object, the target first
};

// The sequence frame by frame without writing anything (what write_sequence writes, and what
// `mcpl gaze train` learns from). Throws as write_sequence does.
class SequenceRenderer {
 public:
  explicit SequenceRenderer(const SequenceOptions& o);
  ~SequenceRenderer();
  SequenceRenderer(const SequenceRenderer&) = delete;
  SequenceRenderer& operator=(const SequenceRenderer&) = delete;
  // The next frame into `f`; false after the last.
  bool next(GeneratedFrame& f);
  const std::string& scene() const;
  const std::string& target_class() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Writes a sequence into `out` (created). Throws std::runtime_error naming what is missing (the
// media folder, an image) or what cannot be written; std::invalid_argument on bad options.
SequenceSummary write_sequence(const std::filesystem::path& out, const SequenceOptions& o,
                               const std::function<void(int done, int total)>& progress = {});

}  // namespace mcpl::gazegen
