// The master as a graph of the runtime (mcpl/hpe/master_graph.hpp).
#include "mcpl/hpe/master_graph.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "mcpl/dds/messages.hpp"
#include "mcpl/runtime.hpp"

namespace mcpl::hpe {

namespace {

using Clock = std::chrono::steady_clock;

struct MasterSetToken {
  FrameSet set;
  CameraList cameras;  // as they were when the set was made
  double ms_triangulate = 0;
};

struct MasterFrameSets : Process {
  Out<MasterSetToken> out{this, "out"};
  DdsIntake* intake;
  Master* master;
  double fps;
  long count = 0;
  MasterFrameSets(DdsIntake* i, Master* m, double f) : intake(i), master(m), fps(f) {}
  std::string kind() const override { return "dds_frame_sets"; }
  MasterSetToken make(const std::vector<Detection>& views) {
    double newest = 0;
    for (const Detection& d : views) newest = std::max(newest, d.stamp);
    const long frame = fps > 0 ? std::lround(newest * fps) : count;
    ++count;
    return {master->select(frame, views), master->camera_list(), 0};
  }
  Task run() override {
    while (!intake->finished()) {
      std::vector<std::vector<Detection>> ready = intake->poll();
      for (const auto& views : ready) co_await out.write(make(views));
      if (ready.empty()) {
        // Nothing yet: the DDS threads are filling the readers. Let the other stages run.
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        co_await yield();
      }
    }
    for (const auto& views : intake->flush()) co_await out.write(make(views));
  }
};

struct MasterTriangulate : Process {
  In<MasterSetToken> in{this, "in"};
  Out<MasterSetToken> out{this, "out"};
  MasterOptions o;
  explicit MasterTriangulate(const MasterOptions& opt) : o(opt) {}
  std::string kind() const override { return "triangulate"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      const auto t0 = Clock::now();
      Master::triangulate(t->set, *t->cameras, o);
      t->ms_triangulate = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      co_await out.write(std::move(*t));
    }
  }
};

struct MasterFollow : Process {
  In<MasterSetToken> in{this, "in"};
  Out<MasterSetToken> out{this, "out"};
  Master* master;
  explicit MasterFollow(Master* m) : master(m) {}
  std::string kind() const override { return "follow"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      master->follow(t->set);
      co_await out.write(std::move(*t));
    }
  }
};

struct MasterPublish : Process {
  In<MasterSetToken> in{this, "in"};
  dds::PeopleWriter people;
  SetFn on_set;
  DdsMasterReport* report;
  MasterPublish(dds::Participant& p, SetFn fn, DdsMasterReport* r) : people(p), on_set(std::move(fn)), report(r) {}
  std::string kind() const override { return "publish"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      people.write(t->set.stamp, t->set.reconstruction.people);
      ++report->sets;
      report->people += static_cast<long>(t->set.reconstruction.people.size());
      report->set_ms.push_back(t->ms_triangulate);
      if (on_set) on_set(t->set, *t->cameras);
    }
  }
};

}  // namespace

DdsMasterReport run_dds_master(const DdsMasterOptions& o, const SetFn& on_set, const std::function<void(const std::string&)>& say) {
  if (o.triangulate_copies < 1 || o.triangulate_copies > 16) throw std::invalid_argument("hpe master: the triangulation takes 1 to 16 copies");
  Master master({}, o.master);
  DdsIntake intake(o, master, say);
  DdsMasterReport& r = intake.report();
  GraphBuilder b("hpe_master");
  auto& sets = b.add<MasterFrameSets>("frame_sets", &intake, &master, o.fps);
  auto tri = replicate<MasterTriangulate>(b, "triangulate", static_cast<std::size_t>(o.triangulate_copies), 4, o.master);
  auto& follow = b.add<MasterFollow>("follow", &master);
  auto& publish = b.add<MasterPublish>("publish", intake.participant(), on_set, &r);
  b.connect(sets.out, tri.in, 4);
  b.connect(tri.out, follow.in, 4);
  b.connect(follow.out, publish.in, 4);
  Graph g = std::move(b).build();
  RunOptions ro;
  ro.executor = ExecutorKind::tbb;
  ro.threads = o.threads;
  (void)run(g, ro);
  r.master = master.stats();
  return r;
}

}  // namespace mcpl::hpe
