#pragma once
// A camera node as a graph of the runtime (the third seed paper's slave node, its worker nodes a
// replicated stage):
//
//   source -> boxes -> pose (k copies, in frame order) -> publish
//               ^                                          |
//               +------ the skeletons of frame f - lag ----+
//
// source   the frames of a folder, a video or a V4L2 camera, each stamped with its capture time
//          (frame / fps for a recording; the wall clock for a camera);
// boxes    the people's boxes: the person detector (CenterNet) on every `detect_every`-th frame,
//          on a frame where nobody is being followed, and on the first `lag` frames; on the
//          others each person's box is the box of their skeleton `lag` frames back (the
//          feedback), and the newest detection's boxes that no followed person covers;
// pose     MoveNet on each person's square crop, the keypoints back in the image's pixels; with
//          `pose_every` N > 1 a followed person goes through the network on one in N of the
//          frames their feedback chain visits, and on the others their keypoints of frame
//          f - lag are carried to frame f by optical flow (keypoint_tracker.hpp), the network
//          taking them again when the flow loses them;
// publish  hands each frame's skeletons on (to a file, to DDS) and feeds their boxes back.
//
// The feedback has `lag` frames of slack, so that many frames are in flight at once (one per
// pose copy is what keeps them busy). The detector's frames are the same whatever the timing,
// so a run's skeletons are the same on any number of threads.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mcpl/hpe/camera_node.hpp"
#include "mcpl/multiview/skeleton.hpp"
#include "mcpl/runtime.hpp"

namespace mcpl::hpe {

struct CameraGraphOptions {
  std::filesystem::path images;  // a folder of images, a video file or /dev/videoN
  CameraNodeOptions node;        // the networks, the crop's margin, the detector's threshold
  int detect_every = 5;          // the detector's period in frames (1: every frame)
  int pose_copies = 2;           // the pose stage's copies (the seed's worker nodes)
  int lag = 2;                   // frames between a skeleton and the box it gives (>= 1)
  int pose_every = 1;            // a followed person's pose network one step in N, the flow between
  double fps = 30;               // a recording's stamps: frame / fps seconds
  double stamp_offset = 0;       // added to a recording's stamps
  int max_frames = 0;            // 0: every frame (a camera: until stopped)
  int loops = 1;                 // a folder read this many times over (benchmarks)
  float follow_min_score = 0.3f; // a keypoint this sure counts for the box it gives
  int follow_min_joints = 5;     // a skeleton with fewer such keypoints is lost
  std::size_t depth = 2;         // the streams' depth
};

struct CameraFrame {
  long frame = 0;
  double stamp = 0;
  int width = 0, height = 0;
  std::vector<multiview::Skeleton2d> people;
  bool detected = false;  // the detector ran on this frame
  int tracked = 0;        // people whose keypoints the flow carried (not the network)
  double ms_detect = 0, ms_pose = 0;  // the detector's and the pose networks' time on it
};

struct CameraRunStats {
  long frames = 0, detector_frames = 0, people = 0;
  long pose_passes = 0, tracked = 0;  // crops through the pose network; people carried by the flow
};

using PublishFn = std::function<void(const CameraFrame&)>;

// The graph; `publish` sees every frame in order (on the runtime's thread of the publish stage).
// Checks the options and loads the networks (throws naming what is wrong) before returning.
Graph build_camera_graph(const CameraGraphOptions& o, PublishFn publish, CameraRunStats& stats);

// The box a followed person gives the next frame: the box of their keypoints at least
// `min_score`, when there are `min_joints` of them; an empty box otherwise.
cv::Rect2f skeleton_box(const multiview::Skeleton2d& s, float min_score, int min_joints);

// The share of the reference run's sure keypoints (min_score) that `run` has within `px`
// pixels, frame by frame, each reference person matched to the run's person of nearest box
// centre: what following or the flow costs against the network on every frame.
double keypoint_agreement(const std::vector<CameraFrame>& ref, const std::vector<CameraFrame>& run, double px, float min_score = 0.3f);

}  // namespace mcpl::hpe
