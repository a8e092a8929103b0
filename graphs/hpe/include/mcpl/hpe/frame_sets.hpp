#pragma once
// The live master's synchronisation: camera messages arrive, each camera's in order, at their
// own pace; frame sets leave, each the views of one moment. A set is complete when every camera
// that is still with us has sent a view at or after the set's stamp, so a recording's sets are
// the same whatever the network's timing. A camera silent for `lost_after_s` is lost: the sets
// go on without it (it is said, with the time) and it is taken in again when it speaks. A
// camera whose writer ended cleanly is done. Time is given by the caller (a virtual clock in
// the tests, the wall clock in the master process).
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "mcpl/hpe/detections.hpp"

namespace mcpl::hpe {

struct FrameSetOptions {
  // A camera's view belongs to the set of the oldest pending view when it is within this of it
  // and nearer than half the camera's own frame period (so a camera one frame ahead, its view
  // of that moment lost, does not lend its next frame to the set).
  double window_s = 0.1;
  double lost_after_s = 1.0;  // a camera silent this long (with nothing pending) is lost
};

struct CameraEvent {
  double at = 0;
  std::string camera;
  std::string what;  // "joined", "lost", "back", "ended"
};

class FrameSetAssembler {
 public:
  explicit FrameSetAssembler(FrameSetOptions o = {});
  void join(const std::string& camera, double now);
  void push(Detection d, double now);     // the camera must have joined
  void end(const std::string& camera, double now);
  // The sets complete at `now`, oldest first.
  std::vector<std::vector<Detection>> ready(double now);
  // Every set still pending (at the end of a run).
  std::vector<std::vector<Detection>> flush();
  // Every camera that joined has ended or is lost, and nothing is pending.
  bool done() const;
  bool has(const std::string& camera) const { return cams_.count(camera) > 0; }
  const std::vector<CameraEvent>& events() const { return events_; }
  // Per camera: lost now?
  std::map<std::string, bool> lost() const;
  // Views that came after their moment's set had gone (a camera catching up after a stall):
  // dropped, per camera.
  const std::map<std::string, std::size_t>& late() const { return late_; }

 private:
  struct Cam {
    std::deque<Detection> queue;
    double last_heard = 0;
    double last_stamp = 0, period = 0;  // the stamps' step, smallest seen (0: not known yet)
    bool stamped = false;
    bool lost = false, ended = false;
  };
  std::vector<Detection> take_set(bool force);
  FrameSetOptions o_;
  std::map<std::string, Cam> cams_;
  std::vector<CameraEvent> events_;
  std::map<std::string, std::size_t> late_;
  double last_set_ = -1e300;  // the oldest stamp of the last set out
};

}  // namespace mcpl::hpe
