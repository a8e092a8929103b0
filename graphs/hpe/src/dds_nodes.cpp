// The camera node and the master over DDS (mcpl/hpe/dds_nodes.hpp).
#include "mcpl/hpe/dds_nodes.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <thread>

#include "mcpl/dds/messages.hpp"
#include "mcpl/multiview/calibration.hpp"

namespace mcpl::hpe {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

struct DdsCamera::Impl {
  dds::Participant participant;
  dds::CalibrationWriter calibration;
  dds::SkeletonWriter skeletons;
  explicit Impl(const DdsCameraOptions& o) : participant(o.dds), calibration(participant), skeletons(participant, o.camera.name, o.queue) {}
};

DdsCamera::DdsCamera(const DdsCameraOptions& o) {
  dds::check_camera_name(o.camera.name);
  impl_ = std::make_unique<Impl>(o);
  impl_->calibration.write(o.camera);
  // A reliable writer with no reader drops what it writes: the frames wait for the master.
  const auto t0 = Clock::now();
  while (impl_->skeletons.readers() == 0) {
    if (seconds_since(t0) > o.wait_master_s)
      throw dds::DdsError("hpe camera " + o.camera.name + ": no master listened on DDS domain " + std::to_string(o.dds.domain) + " within " +
                          std::to_string(static_cast<int>(o.wait_master_s)) + " s (start mcpl hpe master on the same domain)");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

DdsCamera::~DdsCamera() = default;

void DdsCamera::publish(double stamp, const std::vector<multiview::Skeleton2d>& people) { impl_->skeletons.write(stamp, people); }


struct DdsIntake::Impl {
  const DdsMasterOptions o;
  Master& master;
  std::function<void(const std::string&)> say;
  dds::Participant participant;
  dds::CalibrationReader calibrations;
  dds::SkeletonWriterWatch publications;
  FrameSetAssembler sets;
  std::map<std::string, std::unique_ptr<dds::SkeletonReader>> readers;
  std::map<std::string, int> index;
  std::set<std::string> unknown;
  std::map<std::string, double> writers_seen;  // skeleton writers without a reader yet: since when
  DdsMasterReport r;
  Clock::time_point t0 = Clock::now();
  std::size_t told = 0;
  long sets_out = 0;

  Impl(const DdsMasterOptions& opt, Master& m, std::function<void(const std::string&)> s)
      : o(opt), master(m), say(std::move(s)), participant(opt.dds), calibrations(participant), publications(participant), sets(opt.sets) {}

  void tell(const std::string& s) const {
    if (say) say(s);
  }
  void note_unknown(const std::string& name, const std::string& why) {
    if (!unknown.insert(name).second) return;
    ++r.unknown_cameras;
    r.unknown.push_back(name);
    tell("camera " + name + ": " + why + "; its messages are ignored");
  }
  // A camera joins with its first calibration.
  void absorb_calibrations(double now) {
    for (dds::CalibrationMessage& c : calibrations.take()) {
      if (!c.camera) {
        ++r.bad_calibrations;
        tell(c.problem + "; the camera is not taken in");
        continue;
      }
      multiview::Camera cam = *c.camera;
      if (!o.calibration.empty()) {
        const multiview::Camera* known = multiview::find_camera(o.calibration, c.name);
        if (!known) {
          note_unknown(c.name, "not in the master's calibration");
          continue;
        }
        cam = *known;  // the file's, which has the image size
      }
      index[c.name] = master.add_camera(cam);
      if (!readers.count(c.name)) {
        readers[c.name] = std::make_unique<dds::SkeletonReader>(participant, c.name, o.queue);
        sets.join(c.name, now);
        tell("camera " + c.name + " joined");
      }
    }
  }
  bool enough(double now) const { return o.expect_cameras <= 0 || static_cast<int>(readers.size()) >= o.expect_cameras || now > o.wait_first_s; }
  void say_events() {
    for (; told < sets.events().size(); ++told) {
      const CameraEvent& e = sets.events()[told];
      if (e.what == "lost") tell("camera " + e.camera + " lost: silent for " + std::to_string(o.sets.lost_after_s) + " s; going on without it");
      if (e.what == "back") tell("camera " + e.camera + " is back");
      if (e.what == "ended") tell("camera " + e.camera + " ended");
    }
    r.events = sets.events();
    r.late = sets.late();
  }
};

DdsIntake::DdsIntake(const DdsMasterOptions& o, Master& master, std::function<void(const std::string&)> say)
    : impl_(std::make_unique<Impl>(o, master, std::move(say))) {}
DdsIntake::~DdsIntake() = default;

std::vector<std::vector<Detection>> DdsIntake::poll() {
  Impl& m = *impl_;
  const double now = seconds_since(m.t0);
  m.absorb_calibrations(now);
  for (const std::string& name : m.publications.take())
    if (!m.readers.count(name) && !m.unknown.count(name)) m.writers_seen.emplace(name, now);
  // A skeleton writer whose calibration has not come within a second is not a camera we know.
  for (auto it = m.writers_seen.begin(); it != m.writers_seen.end();) {
    if (m.readers.count(it->first)) {
      it = m.writers_seen.erase(it);
    } else if (now - it->second > 1.0) {
      m.note_unknown(it->first, "publishes skeletons but sent no calibration the master can use");
      it = m.writers_seen.erase(it);
    } else {
      ++it;
    }
  }
  for (auto& [name, reader] : m.readers) {
    dds::WriterEnd end = dds::WriterEnd::none;
    for (dds::SkeletonMessage& msg : reader->take(end, m.r.foreign_messages, m.r.keypoints_dropped)) {
      Detection d;
      d.camera = name;
      d.camera_index = m.index[name];
      d.stamp = msg.stamp;
      d.people = std::move(msg.people);
      // As the detection files: a keypoint outside its camera's image is not an observation.
      const multiview::Camera& cam = m.master.cameras()[static_cast<std::size_t>(d.camera_index)];
      for (multiview::Skeleton2d& sk : d.people)
        for (multiview::Keypoint& k : sk.joints)
          if (k.confidence > 0 && !cam.inside(k.pixel)) {
            k = {};
            ++m.r.keypoints_dropped;
          }
      ++m.r.views[name];
      m.sets.push(std::move(d), now);
    }
    if (end == dds::WriterEnd::ended) m.sets.end(name, now);
  }
  std::vector<std::vector<Detection>> out;
  if (m.enough(now)) out = m.sets.ready(now);
  if (m.o.max_sets > 0 && m.sets_out + static_cast<long>(out.size()) > m.o.max_sets) out.resize(static_cast<std::size_t>(std::max(0L, m.o.max_sets - m.sets_out)));
  m.sets_out += static_cast<long>(out.size());
  m.say_events();
  if (m.readers.empty() && now > m.o.wait_first_s)
    throw dds::DdsError("hpe master: no camera on DDS domain " + std::to_string(m.o.dds.domain) + " within " + std::to_string(static_cast<int>(m.o.wait_first_s)) +
                        " s");
  return out;
}

std::vector<std::vector<Detection>> DdsIntake::flush() {
  if (impl_->o.max_sets > 0 && impl_->sets_out >= impl_->o.max_sets) return {};
  auto out = impl_->sets.flush();
  impl_->sets_out += static_cast<long>(out.size());
  impl_->say_events();
  return out;
}

bool DdsIntake::finished() const {
  const Impl& m = *impl_;
  if (m.o.max_sets > 0 && m.sets_out >= m.o.max_sets) return true;
  return m.enough(seconds_since(m.t0)) && m.sets.done();
}

DdsMasterReport& DdsIntake::report() { return impl_->r; }
dds::Participant& DdsIntake::participant() { return impl_->participant; }

}  // namespace mcpl::hpe
