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

namespace {

// The cameras that publish skeletons, from DDS's own discovery data (the built-in publication
// topic): how the master sees a camera that never sent a calibration.
class PublicationWatch {
 public:
  explicit PublicationWatch(dds::Participant& p)
      : reader_(dds::check(dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr), "reading DDS's publications")) {}
  ~PublicationWatch() { dds_delete(reader_); }
  PublicationWatch(const PublicationWatch&) = delete;
  PublicationWatch& operator=(const PublicationWatch&) = delete;
  // Camera names of new skeleton writers.
  std::vector<std::string> take() {
    std::vector<std::string> out;
    void* samples[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_take(reader_, samples, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string topic = e->topic_name ? e->topic_name : "";
      const std::string prefix = dds::slave_topic("");
      if (topic.rfind(prefix, 0) == 0) out.push_back(topic.substr(prefix.size()));
    }
    if (n > 0) dds_return_loan(reader_, samples, n);
    return out;
  }

 private:
  dds_entity_t reader_;
};

}  // namespace

DdsMasterReport run_dds_master(const DdsMasterOptions& o, const std::function<void(const FrameSet&, const std::vector<multiview::Camera>&)>& on_set,
                               const std::function<void(const std::string&)>& say) {
  const auto tell = [&say](const std::string& s) {
    if (say) say(s);
  };
  dds::Participant participant(o.dds);
  dds::CalibrationReader calibrations(participant);
  dds::PeopleWriter people_out(participant);
  PublicationWatch publications(participant);
  Master master({}, o.master);
  FrameSetAssembler sets(o.sets);
  std::map<std::string, std::unique_ptr<dds::SkeletonReader>> readers;
  std::map<std::string, int> index;
  std::set<std::string> unknown;
  DdsMasterReport r;
  const auto t0 = Clock::now();
  const auto note_unknown = [&](const std::string& name, const std::string& why) {
    if (!unknown.insert(name).second) return;
    ++r.unknown_cameras;
    r.unknown.push_back(name);
    tell("camera " + name + ": " + why + "; its messages are ignored");
  };
  const auto emit = [&](std::vector<Detection>& views, double now) {
    const auto s0 = Clock::now();
    long frame = r.sets;
    double newest = 0;
    for (const Detection& d : views) newest = std::max(newest, d.stamp);
    if (o.fps > 0) frame = std::lround(newest * o.fps);
    FrameSet f = master.step(frame, views);
    r.set_ms.push_back(seconds_since(s0) * 1000);
    people_out.write(f.stamp, f.reconstruction.people);
    ++r.sets;
    r.people += static_cast<long>(f.reconstruction.people.size());
    (void)now;
    if (on_set) on_set(f, master.cameras());
  };
  // A camera joins with its first calibration.
  const auto absorb_calibrations = [&](double now) {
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
  };
  std::map<std::string, double> writers_seen;  // skeleton writers without a reader yet: since when
  for (;;) {
    const double now = seconds_since(t0);
    absorb_calibrations(now);
    for (const std::string& name : publications.take())
      if (!readers.count(name) && !unknown.count(name)) writers_seen.emplace(name, now);
    // A skeleton writer whose calibration has not come within a second is not a camera we know.
    for (auto it = writers_seen.begin(); it != writers_seen.end();) {
      if (readers.count(it->first)) {
        it = writers_seen.erase(it);
      } else if (now - it->second > 1.0) {
        note_unknown(it->first, "publishes skeletons but sent no calibration the master can use");
        it = writers_seen.erase(it);
      } else {
        ++it;
      }
    }
    // The cameras' skeletons.
    for (auto& [name, reader] : readers) {
      dds::WriterEnd end = dds::WriterEnd::none;
      for (dds::SkeletonMessage& m : reader->take(end, r.foreign_messages)) {
        Detection d;
        d.camera = name;
        d.camera_index = index[name];
        d.stamp = m.stamp;
        d.people = std::move(m.people);
        ++r.views[name];
        sets.push(std::move(d), now);
      }
      if (end == dds::WriterEnd::ended) sets.end(name, now);
    }
    const bool enough = o.expect_cameras <= 0 || static_cast<int>(readers.size()) >= o.expect_cameras || now > o.wait_first_s;
    if (enough)
      for (std::vector<Detection>& views : sets.ready(now)) {
        emit(views, now);
        if (o.max_sets > 0 && r.sets >= o.max_sets) break;
      }
    for (std::size_t k = r.events.size(); k < sets.events().size(); ++k) {
      const CameraEvent& e = sets.events()[k];
      if (e.what == "lost") tell("camera " + e.camera + " lost: silent for " + std::to_string(o.sets.lost_after_s) + " s; going on without it");
      if (e.what == "back") tell("camera " + e.camera + " is back");
      if (e.what == "ended") tell("camera " + e.camera + " ended");
    }
    r.events = sets.events();
    if (o.max_sets > 0 && r.sets >= o.max_sets) break;
    if (readers.empty() && now > o.wait_first_s)
      throw dds::DdsError("hpe master: no camera on DDS domain " + std::to_string(o.dds.domain) + " within " + std::to_string(static_cast<int>(o.wait_first_s)) +
                          " s");
    if (enough && sets.done()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (std::vector<Detection>& views : sets.flush()) emit(views, seconds_since(t0));
  r.events = sets.events();
  r.master = master.stats();
  return r;
}

}  // namespace mcpl::hpe
