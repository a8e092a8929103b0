// The live master's synchronisation (mcpl/hpe/frame_sets.hpp).
#include "mcpl/hpe/frame_sets.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace mcpl::hpe {

FrameSetAssembler::FrameSetAssembler(FrameSetOptions o) : o_(o) {
  if (!(o_.window_s > 0) || !(o_.lost_after_s > 0)) throw std::invalid_argument("hpe master: the window and the loss timeout must be positive");
}

void FrameSetAssembler::join(const std::string& camera, double now) {
  Cam& c = cams_[camera];
  c.last_heard = now;
  events_.push_back({now, camera, "joined"});
}

void FrameSetAssembler::push(Detection d, double now) {
  const auto it = cams_.find(d.camera);
  if (it == cams_.end()) throw std::logic_error("hpe master: a view of camera '" + d.camera + "', which has not joined");
  Cam& c = it->second;
  if (c.lost || c.ended) events_.push_back({now, d.camera, "back"});
  c.lost = c.ended = false;
  c.last_heard = now;
  if (c.stamped && d.stamp > c.last_stamp) c.period = c.period > 0 ? std::min(c.period, d.stamp - c.last_stamp) : d.stamp - c.last_stamp;
  // Its moment's set has gone without it: a camera catching up after a stall. Counted, dropped
  // (a set of late views alone would come out of order). Within half the camera's period of the
  // last set's oldest view it would have belonged to that set; with no period known yet, only
  // a view no newer than it is late.
  const bool late = c.period > 0 ? d.stamp - last_set_ < std::min(o_.window_s, 0.5 * c.period) : d.stamp <= last_set_;
  if (late) {
    ++late_[d.camera];
    return;
  }
  c.stamped = true;
  c.last_stamp = d.stamp;
  c.queue.push_back(std::move(d));
}

void FrameSetAssembler::end(const std::string& camera, double now) {
  const auto it = cams_.find(camera);
  if (it == cams_.end() || it->second.ended) return;
  it->second.ended = true;
  events_.push_back({now, camera, "ended"});
}

std::vector<Detection> FrameSetAssembler::take_set(bool force) {
  double oldest = std::numeric_limits<double>::infinity();
  for (const auto& [name, c] : cams_)
    if (!c.queue.empty()) oldest = std::min(oldest, c.queue.front().stamp);
  if (oldest == std::numeric_limits<double>::infinity()) return {};
  // A camera still with us that has sent nothing pending may yet send a view of this moment.
  if (!force)
    for (const auto& [name, c] : cams_)
      if (c.queue.empty() && !c.lost && !c.ended) return {};
  std::vector<Detection> set;
  for (auto& [name, c] : cams_) {
    const double tolerance = c.period > 0 ? std::min(o_.window_s, 0.5 * c.period) : o_.window_s;
    if (!c.queue.empty() && c.queue.front().stamp - oldest < tolerance) {
      set.push_back(std::move(c.queue.front()));
      c.queue.pop_front();
    }
  }
  last_set_ = oldest;
  return set;
}

std::vector<std::vector<Detection>> FrameSetAssembler::ready(double now) {
  for (auto& [name, c] : cams_)
    if (!c.lost && !c.ended && c.queue.empty() && now - c.last_heard > o_.lost_after_s) {
      c.lost = true;
      events_.push_back({now, name, "lost"});
    }
  std::vector<std::vector<Detection>> out;
  for (;;) {
    std::vector<Detection> s = take_set(false);
    if (s.empty()) break;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::vector<Detection>> FrameSetAssembler::flush() {
  std::vector<std::vector<Detection>> out;
  for (;;) {
    std::vector<Detection> s = take_set(true);
    if (s.empty()) break;
    out.push_back(std::move(s));
  }
  return out;
}

bool FrameSetAssembler::done() const {
  if (cams_.empty()) return false;
  for (const auto& [name, c] : cams_)
    if (!c.queue.empty() || (!c.lost && !c.ended)) return false;
  return true;
}

std::map<std::string, bool> FrameSetAssembler::lost() const {
  std::map<std::string, bool> m;
  for (const auto& [name, c] : cams_) m[name] = c.lost;
  return m;
}

}  // namespace mcpl::hpe
