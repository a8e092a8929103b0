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
// frame's pixels), classes.txt, and sequence.json (the options and each frame's homography).
// The same options and seed give the same files.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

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

// Writes a sequence into `out` (created). Throws std::runtime_error naming what is missing (the
// media folder, an image) or what cannot be written; std::invalid_argument on bad options.
SequenceSummary write_sequence(const std::filesystem::path& out, const SequenceOptions& o,
                               const std::function<void(int done, int total)>& progress = {});

}  // namespace mcpl::gazegen
