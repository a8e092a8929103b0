#pragma once
// The master's work on one frame set (the third seed paper's master node, done right): the
// latest view of each camera; views older than the synchronisation window (against the newest
// of the set) and views whose stamp goes back in time for their camera are rejected and counted
// (the seed's filter never rejected anything); the people associated across views and
// triangulated; each person given an id that follows it from set to set, and optionally its
// joints smoothed over time.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/hpe/detections.hpp"
#include "mcpl/multiview/reconstruction.hpp"

namespace mcpl::hpe {

struct MasterOptions {
  multiview::ReconstructionOptions reconstruction;
  double window_s = 0.1;  // a view more than this older than the set's newest is stale
  double smoothing = 0;   // 0: none; a in (0, 1): joint = a * previous + (1 - a) * new, for a followed person
  double follow_mm = 300; // a person is the same as last set's when their joints are this close (mean)
};

struct MasterStats {
  std::size_t frame_sets = 0, views = 0, stale = 0, backwards = 0, unmatched = 0, people = 0, duplicates = 0;
  std::map<std::string, std::size_t> views_per_camera;  // used views
};

struct FrameSet {
  long frame = 0;
  double stamp = 0;  // the newest view's
  std::vector<std::string> used, stale, backwards;  // camera names
  multiview::Reconstruction reconstruction;
  std::vector<multiview::CameraView> views;  // the views used (the people's `views` index them)
  std::vector<int> ids;  // per person
};

using CameraList = std::shared_ptr<const std::vector<multiview::Camera>>;

class Master {
 public:
  Master(std::vector<multiview::Camera> cameras, MasterOptions o);
  // The three steps of a set, each its own process in the master's graph (master_graph.hpp):
  // select   the views used: stale and backwards ones rejected and counted (per-camera state);
  // triangulate  association and triangulation (no state: replicable; the cameras given);
  // follow   the people's ids from set to set and the smoothing (state of its own).
  // select and follow touch disjoint state, so two threads may run them at once.
  FrameSet select(long frame, const std::vector<Detection>& views);
  static void triangulate(FrameSet& f, const std::vector<multiview::Camera>& cameras, const MasterOptions& o);
  void follow(FrameSet& f);
  // The three in a row.
  FrameSet step(long frame, const std::vector<Detection>& views);

  MasterStats stats() const;
  const std::vector<multiview::Camera>& cameras() const { return *cameras_; }
  // The cameras as they are now, shared (a camera joining later makes a new list).
  CameraList camera_list() const { return cameras_; }
  const MasterOptions& options() const { return o_; }
  // A camera that joins while running (its calibration came over DDS): its index for views.
  int add_camera(const multiview::Camera& c);

 private:
  struct Track {
    int id;
    multiview::Person3d person;
  };
  CameraList cameras_;
  MasterOptions o_;
  MasterStats selected_, followed_;  // select's counts, follow's
  std::map<std::string, double> last_stamp_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

// One JSON line: frame, stamp, people (id, joints as [x, y, z] mm or null, per joint the cameras
// used and the reprojection error), the cameras used, stale and going backwards, unmatched.
std::string frame_set_json(const FrameSet& f, const std::vector<multiview::Camera>& cameras);

}  // namespace mcpl::hpe
