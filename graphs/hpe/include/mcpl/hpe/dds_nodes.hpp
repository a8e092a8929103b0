#pragma once
// The camera node and the master as separate processes over DDS (nodes/dds/): what `mcpl hpe
// camera` and `mcpl hpe master` run.
//
// A camera publishes its calibration (latched), waits for a master to listen, then each frame's
// skeletons on rt/slave_<camera>; its end (a clean exit) disposes the topic's instance.
// The master takes in every camera whose calibration arrives (and, given a calibration file,
// only the cameras in it), reads each camera's skeletons, and builds frame sets
// (frame_sets.hpp): a camera that dies or stalls is lost after `lost_after_s` and the sets go
// on without it; one that comes back is taken in again. Skeletons on a topic no calibration
// has announced, calibrations of cameras the file does not have, and messages that name
// another camera than their topic's are rejected and counted.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/dds/participant.hpp"
#include "mcpl/hpe/detections.hpp"
#include "mcpl/hpe/frame_sets.hpp"
#include "mcpl/hpe/master.hpp"

namespace mcpl::hpe {

struct DdsCameraOptions {
  multiview::Camera camera;  // its name names the topics
  dds::ParticipantOptions dds;
  int queue = 32;            // the skeleton channel's depth (samples)
  double wait_master_s = 30; // how long to wait for a master before giving up
};

class DdsCamera {
 public:
  // Publishes the calibration and waits for a master's reader (throws dds::DdsError naming the
  // domain when none comes in time).
  explicit DdsCamera(const DdsCameraOptions& o);
  ~DdsCamera();
  DdsCamera(const DdsCamera&) = delete;
  DdsCamera& operator=(const DdsCamera&) = delete;
  void publish(double stamp, const std::vector<multiview::Skeleton2d>& people);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DdsMasterOptions {
  dds::ParticipantOptions dds;
  MasterOptions master;
  FrameSetOptions sets;
  std::vector<multiview::Camera> calibration;  // empty: take each camera's own over DDS
  int queue = 32;
  double wait_first_s = 30;  // for the first camera
  int expect_cameras = 0;    // > 0: no set before this many cameras joined (or wait_first_s passed)
  double fps = 0;            // > 0: a set's frame number is round(stamp * fps); else its index
  long max_sets = 0;         // > 0: stop after this many sets
  int triangulate_copies = 1;  // copies of the master graph's triangulation stage
  int threads = 2;           // the runtime's threads
};

struct DdsMasterReport {
  long sets = 0, people = 0;
  std::size_t unknown_cameras = 0;      // skeletons or calibrations of cameras not taken in
  std::size_t foreign_messages = 0;     // a message naming another camera than its topic's
  std::size_t bad_calibrations = 0;     // calibrations that cannot be a camera
  std::size_t keypoints_dropped = 0;    // not finite, or outside the camera's image (when its size is known)
  std::vector<std::string> unknown;     // their names
  std::vector<CameraEvent> events;      // joined, lost, back, ended
  std::map<std::string, long> views;    // per camera, views received
  std::map<std::string, std::size_t> late;  // per camera, views that came after their set had gone (dropped)
  std::vector<double> set_ms;           // the master's time per set (association + triangulation)
  MasterStats master;
};

// The master's intake from DDS: calibrations (cameras join), skeleton writers without one
// (unknown cameras), each camera's skeletons into the frame sets (frame_sets.hpp). The master
// graph's source (master_graph.hpp) calls it; cameras join `master` as they come.
class DdsIntake {
 public:
  DdsIntake(const DdsMasterOptions& o, Master& master, std::function<void(const std::string&)> say);
  ~DdsIntake();
  DdsIntake(const DdsIntake&) = delete;
  DdsIntake& operator=(const DdsIntake&) = delete;
  // One look at DDS; the sets complete now. Throws dds::DdsError when no camera came in time.
  std::vector<std::vector<Detection>> poll();
  // Every set still pending (at the end).
  std::vector<std::vector<Detection>> flush();
  // Every camera that joined has ended or is lost (or max_sets are out).
  bool finished() const;
  DdsMasterReport& report();
  dds::Participant& participant();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcpl::hpe
