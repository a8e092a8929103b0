// mcpl hpe camera and mcpl hpe master: the human-pose pipeline's processes over DDS
// (docs/hpe.md, "Distributed over DDS").
//   hpe camera  one camera node: its images through the camera graph (or its recorded
//               detections, replayed), each frame's skeletons published on rt/slave_<camera>
//   hpe master  the master: cameras taken in as their calibrations come, frame sets
//               triangulated, one JSON line per set, a report of the cameras lost and back
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "mcpl/hpe/camera_graph.hpp"
#include "mcpl/hpe/dds_nodes.hpp"
#include "mcpl/hpe/master_graph.hpp"
#include "mcpl/hpe_args.hpp"
#include "mcpl/multiview/calibration.hpp"
#include "mcpl/output.hpp"

namespace mcpl::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct CameraCli {
  CalibrationArgs calib;
  std::string name, images, detections, out;
  hpe::CameraGraphOptions g;
  hpe::DdsCameraOptions d;
  double pace = 0;
  int threads = 2;
  bool no_dds = false, network = false, json = false, quiet = false;
};

// Waits until frame i is due at `pace` frames per second after t0 (0: no pacing).
void pace_to(Clock::time_point t0, long i, double pace) {
  if (pace <= 0) return;
  std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(static_cast<double>(i) / pace)));
}

int run_camera(CameraCli c) {
  if (c.images.empty() == c.detections.empty()) throw std::invalid_argument("hpe camera: give --images (run the networks) or --detections (replay), one of them");
  const std::vector<multiview::Camera> cams = c.calib.read();
  const multiview::Camera* me = multiview::find_camera(cams, c.name);
  if (!me) throw std::invalid_argument("hpe camera: camera '" + c.name + "' is not in " + c.calib.file);
  c.d.camera = *me;
  c.d.dds.loopback = !c.network;
  std::unique_ptr<hpe::DdsCamera> dds;
  if (!c.out.empty()) fs::create_directories(c.out);
  long frames = 0, people = 0;
  Clock::time_point t0 = Clock::now();
  const auto publish = [&](const hpe::Detection& det) {
    pace_to(t0, frames, c.pace);
    if (dds) dds->publish(det.stamp, det.people);
    if (!c.out.empty()) write_file((fs::path(c.out) / (det.camera + "_" + std::to_string(det.frame) + ".json")).string(), hpe::detection_json(det) + "\n");
    ++frames;
    people += static_cast<long>(det.people.size());
    if (!c.quiet && frames % 10 == 0) std::cerr << "mcpl: hpe camera " << c.name << ": " << frames << " frames\n";
  };
  hpe::CameraRunStats stats;
  if (!c.detections.empty()) {
    // A recorded camera: its detection files, in frame order.
    hpe::DetectionSet set = hpe::read_detections(c.detections, cams);
    if (!c.no_dds) dds = std::make_unique<hpe::DdsCamera>(c.d);
    t0 = Clock::now();
    for (auto& [frame, views] : set.frames)
      for (hpe::Detection& det : views)
        if (det.camera == c.name) publish(det);
  } else {
    c.g.images = c.images;
    Graph graph = hpe::build_camera_graph(
        c.g,
        [&](const hpe::CameraFrame& f) {
          // Pixels of an image of another size than the calibrated one would be triangulated
          // through the wrong camera.
          if (me->width > 0 && (f.width != me->width || f.height != me->height))
            throw std::invalid_argument("hpe camera: frame " + std::to_string(f.frame) + " of " + c.images + " is " + std::to_string(f.width) + " x " +
                                        std::to_string(f.height) + " pixels, camera '" + c.name + "' is calibrated at " + std::to_string(me->width) +
                                        " x " + std::to_string(me->height));
          hpe::Detection det;
          det.camera = c.name;
          det.frame = f.frame;
          det.stamp = f.stamp;
          det.people = f.people;
          publish(det);
        },
        stats);
    // The networks are loaded: only now does the camera announce itself, so that the master
    // does not count the loading as a camera gone silent.
    if (!c.no_dds) dds = std::make_unique<hpe::DdsCamera>(c.d);
    t0 = Clock::now();
    RunOptions ro;
    ro.executor = ExecutorKind::tbb;
    ro.threads = c.threads;
    (void)run(graph, ro);
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  if (c.json) {
    std::cout << nlohmann::json{{"camera", c.name},       {"frames", frames},  {"people", people}, {"seconds", secs},
                                {"fps", frames / std::max(secs, 1e-9)}, {"detector_frames", stats.detector_frames},
                                {"pose_passes", stats.pose_passes},      {"carried_by_flow", stats.tracked}}
                     .dump()
              << "\n";
  } else {
    std::cout << "mcpl hpe camera " << c.name << ": " << frames << " frames, " << people << " skeletons in " << secs << " s (" << frames / std::max(secs, 1e-9)
              << " fps)";
    if (c.detections.empty()) std::cout << "; the detector on " << stats.detector_frames << " of them";
    std::cout << (dds ? "; published on " + std::string(dds::slave_topic(c.name)) : std::string()) << "\n";
  }
  return kOk;
}

struct MasterCli {
  CalibrationArgs calib;
  std::string out, report;
  hpe::DdsMasterOptions o;
  bool network = false, quiet = false;
};

int run_master(MasterCli c) {
  if (!c.calib.file.empty()) c.o.calibration = c.calib.read();
  c.o.dds.loopback = !c.network;
  std::ostringstream lines;
  const hpe::DdsMasterReport r = hpe::run_dds_master(
      c.o, [&](const hpe::FrameSet& f, const std::vector<multiview::Camera>& cams) { lines << hpe::frame_set_json(f, cams) << "\n"; },
      [&](const std::string& s) {
        if (!c.quiet) std::cerr << "mcpl: hpe master: " << s << "\n";
      });
  write_file(c.out, lines.str());
  std::vector<double> ms = r.set_ms;
  std::sort(ms.begin(), ms.end());
  const double p50 = ms.empty() ? 0 : ms[ms.size() / 2];
  nlohmann::json events = nlohmann::json::array();
  for (const hpe::CameraEvent& e : r.events) events.push_back({{"at_s", e.at}, {"camera", e.camera}, {"what", e.what}});
  const nlohmann::json rep = {{"sets", r.sets},
                              {"people", r.people},
                              {"views", r.views},
                              {"late", r.late},
                              {"stale", r.master.stale},
                              {"backwards", r.master.backwards},
                              {"duplicates", r.master.duplicates},
                              {"unknown_cameras", r.unknown},
                              {"foreign_messages", r.foreign_messages},
                              {"bad_calibrations", r.bad_calibrations},
                              {"keypoints_dropped", r.keypoints_dropped},
                              {"events", events},
                              {"master_ms_p50", p50}};
  if (!c.report.empty()) write_file(c.report, rep.dump(2) + "\n");
  std::vector<std::string> lost;
  for (const hpe::CameraEvent& e : r.events)
    if (e.what == "lost") lost.push_back(e.camera);
  std::cout << "mcpl hpe master: " << r.sets << " frame sets from " << r.views.size() << " cameras, " << r.people << " people triangulated; "
            << r.master.stale << " views stale, " << lost.size() << " cameras lost";
  for (const std::string& l : lost) std::cout << " " << l;
  std::size_t late = 0;
  for (const auto& [cam, n] : r.late) late += n;
  std::cout << ", " << late << " views too late for their set, " << r.unknown.size() << " unknown cameras rejected, " << r.foreign_messages << " foreign messages; set time p50 " << p50 << " ms; wrote "
            << c.out << "\n";
  return kOk;
}

}  // namespace

void add_hpe_nodes(CLI::App* h, Command& selected) {
  auto c = std::make_shared<CameraCli>();
  CLI::App* cs = h->add_subcommand("camera",
                                   "One camera node: its images through the camera graph (person detector, pose workers), or its recorded detection "
                                   "files replayed, each frame's skeletons published over DDS on rt/slave_<camera>");
  add_calibration_args(cs, c->calib);
  cs->add_option("--name", c->name, "The camera's name in the calibration (names its topic)")->required();
  cs->add_option("--images", c->images, "Its images: a folder, a video file or /dev/videoN");
  cs->add_option("--detections", c->detections, "Or its recorded detection files (a folder; this camera's are replayed)");
  cs->add_option("--out", c->out, "Also write each frame's detection file into this folder");
  cs->add_option("--domain", c->d.dds.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cs->add_flag("--network", c->network, "Use Cyclone DDS's own network configuration ($CYCLONEDDS_URI) instead of loopback only");
  cs->add_option("--pace", c->pace, "Publish at most this many frames per second (a recording played as a live camera; 0: as fast as it goes)")
      ->check(CLI::NonNegativeNumber);
  cs->add_option("--fps", c->g.fps, "A recording's frame rate: frame N is stamped N / fps seconds")->check(CLI::PositiveNumber)->capture_default_str();
  cs->add_option("--detect-every", c->g.detect_every, "Run the person detector every N frames, following the people's skeletons between")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cs->add_option("--pose-every", c->g.pose_every,
                 "Run the pose network on a followed person one step in N, carrying their keypoints by optical flow between (1: every frame)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cs->add_option("--pose-copies", c->g.pose_copies, "Copies of the pose stage (the seed's worker nodes)")->check(CLI::Range(1, 16))->capture_default_str();
  add_camera_node_args(cs, c->g.node);
  cs->add_option("--threads", c->threads, "The runtime's threads")->check(CLI::Range(1, 64))->capture_default_str();
  cs->add_option("--frames", c->g.max_frames, "Stop after this many frames (0: all)")->check(CLI::NonNegativeNumber);
  cs->add_option("--loops", c->g.loops, "Read the folder this many times over (benchmarks)")->check(CLI::Range(1, 1000));
  cs->add_option("--queue", c->d.queue, "The skeleton channel's depth in samples")->check(CLI::Range(1, 4096))->capture_default_str();
  cs->add_option("--wait", c->d.wait_master_s, "Seconds to wait for a master")->check(CLI::PositiveNumber)->capture_default_str();
  cs->add_flag("--no-dds", c->no_dds, "Publish nothing (with --out: the camera graph alone)");
  cs->add_flag("--json", c->json, "Print the run's figures as JSON");
  cs->add_flag("--quiet", c->quiet, "No progress lines");
  cs->callback([c, &selected] { selected = [c] { return run_camera(*c); }; });

  auto m = std::make_shared<MasterCli>();
  CLI::App* ms = h->add_subcommand("master",
                                   "The master over DDS: every camera that publishes its calibration is taken in, frame sets are built and "
                                   "triangulated until every camera has ended or is lost; one JSON line per set");
  add_calibration_args(ms, m->calib, false);
  ms->add_option("--out", m->out, "The JSON-lines file to write")->required();
  ms->add_option("--report", m->report, "Also write the run's report (cameras lost and back, rejections) as JSON");
  ms->add_option("--domain", m->o.dds.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  ms->add_flag("--network", m->network, "Use Cyclone DDS's own network configuration ($CYCLONEDDS_URI) instead of loopback only");
  ms->add_option("--window", m->o.sets.window_s, "Views within this many seconds make one frame set")->check(CLI::PositiveNumber)->capture_default_str();
  ms->add_option("--lost-after", m->o.sets.lost_after_s, "A camera silent this many seconds is lost, and the sets go on without it")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  ms->add_option("--expect", m->o.expect_cameras, "Wait for this many cameras before the first set (at most --wait seconds)")->check(CLI::Range(0, 1000));
  ms->add_option("--wait", m->o.wait_first_s, "Seconds to wait for the first camera")->check(CLI::PositiveNumber)->capture_default_str();
  ms->add_option("--fps", m->o.fps, "Number a set's frame as round(stamp x fps) (0: by order)")->check(CLI::NonNegativeNumber);
  ms->add_option("--max-sets", m->o.max_sets, "Stop after this many sets")->check(CLI::NonNegativeNumber);
  ms->add_option("--triangulate-copies", m->o.triangulate_copies, "Copies of the master graph's triangulation stage")->check(CLI::Range(1, 16))->capture_default_str();
  ms->add_option("--threads", m->o.threads, "The runtime's threads")->check(CLI::Range(1, 64))->capture_default_str();
  ms->add_option("--smoothing", m->o.master.smoothing, "Temporal smoothing of a followed person's joints, in [0, 1)")->check(CLI::Range(0.0, 0.999));
  ms->add_flag("--quiet", m->quiet, "No progress lines");
  ms->callback([m, &selected] {
    selected = [m] {
      m->o.master.window_s = m->o.sets.window_s;
      return run_master(*m);
    };
  });
}

}  // namespace mcpl::cli
