// hpe_bench: the multi-camera human pose pipeline's figures (docs/hpe.md).
//   the master: the geometry case of the issue (the CMU Panoptic truth of 160906_band1 and
//   _band2 through 5 of the session's real HD cameras, 1 px of noise; MPJPE, PCK) and its time
//   per frame set (association and triangulation, one thread), with and without an outlier camera;
//   the camera node: frames per second of the camera graph (detector every 5th frame, people
//   followed between, two pose copies) with MoveNet lightning and thunder, on 1 and 2 threads,
//   and what following costs: the share of keypoints within 10 px of the detector-on-every-frame
//   run's. The recording: --images (a video or a folder of one camera's consecutive frames), by
//   default opencv-doc's vtest.avi (people walking, 768 x 576), its first --frames frames.
//   ./bench/hpe_bench [--json] [--panoptic DIR] [--cameras N] [--repeats K] [--images DIR] [--frames N] [--detect-every N] [--pose-every N] [--no-camera]
// DIR holds 160906_band1/, 160906_band2/ and demo/ (default: ../shared/data/panoptic beside the sources).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mcpl/hpe/camera_graph.hpp"
#include "mcpl/hpe/geometry.hpp"
#include "mcpl/multiview/calibration.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mcpl;

double pct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::vector<std::vector<hpe::TruePerson>> truth_of(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const char* session : {"160906_band1", "160906_band2"})
    for (const auto& e : fs::directory_iterator(dir / session / "hdPose3d_stage1_coco19"))
      if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::vector<hpe::TruePerson>> frames;
  for (const auto& f : files) frames.push_back(hpe::read_panoptic_bodies(f));
  return frames;
}

// The master's time per frame set over every draw (median and 95th percentile).
std::pair<double, double> master_ms(const std::vector<multiview::Camera>& cams, const std::vector<std::vector<hpe::TruePerson>>& frames,
                                    hpe::SyntheticOptions so, int repeats) {
  std::vector<double> ms;
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (int r = 0; r < repeats; ++r) {
      so.seed = 1 + 1000 * f + static_cast<std::uint64_t>(r);
      const auto views = hpe::synthesise_views(cams, frames[f], so);
      const auto t0 = std::chrono::steady_clock::now();
      const auto rec = multiview::reconstruct(cams, views, {});
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (rec.people.empty()) throw std::runtime_error("hpe_bench: nobody reconstructed");
    }
  return {pct(ms, 0.5), pct(ms, 0.95)};
}

struct CameraFigures {
  double fps = 0, ms_detect = 0, ms_pose = 0;
  long detector_frames = 0, skeletons = 0, pose_passes = 0;
  std::vector<hpe::CameraFrame> frames;
};

CameraFigures camera_run(const fs::path& images, bool thunder, int threads, int detect_every, int pose_every, int frames) {
  hpe::CameraGraphOptions o;
  o.images = images;
  o.node.thunder = thunder;
  o.detect_every = detect_every;
  o.pose_every = pose_every;
  o.pose_copies = 2;
  o.max_frames = frames;
  CameraFigures c;
  hpe::CameraRunStats st;
  Graph g = hpe::build_camera_graph(o, [&c](const hpe::CameraFrame& f) { c.frames.push_back(f); }, st);
  RunOptions ro;
  ro.executor = ExecutorKind::tbb;
  ro.threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  (void)run(g, ro);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.fps = static_cast<double>(c.frames.size()) / s;
  std::vector<double> det, pose;
  for (const auto& f : c.frames) {
    if (f.detected) det.push_back(f.ms_detect);
    pose.push_back(f.ms_pose);
  }
  c.ms_detect = pct(det, 0.5);
  c.ms_pose = pct(pose, 0.5);
  c.detector_frames = st.detector_frames;
  c.skeletons = st.people;
  c.pose_passes = st.pose_passes;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  fs::path panoptic = fs::path(MCPL_SOURCE_DIR) / ".." / "shared" / "data" / "panoptic";
  int cameras = 5, repeats = 20, camera_frames = 120, detect_every = 5, pose_every = 1;
  bool camera = true;
  fs::path images;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--panoptic") && i + 1 < argc) panoptic = argv[++i];
    else if (!std::strcmp(argv[i], "--cameras") && i + 1 < argc) cameras = std::max(2, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--images") && i + 1 < argc) images = argv[++i];
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) camera_frames = std::max(10, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--no-camera")) camera = false;
    else if (!std::strcmp(argv[i], "--detect-every") && i + 1 < argc) detect_every = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--pose-every") && i + 1 < argc) pose_every = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "hpe_bench: unknown option '%s' (--json, --panoptic DIR, --cameras N, --repeats K, --images DIR, --frames N, --detect-every N, --pose-every N, --no-camera)\n", argv[i]);
      return 1;
    }
  }
  try {
    const fs::path calib = panoptic / "160906_band1" / "calibration_160906_band1.json";
    if (!fs::exists(calib)) throw std::runtime_error(calib.string() + ": not found (give the CMU Panoptic samples' folder with --panoptic DIR)");
    const std::vector<multiview::Camera> all = multiview::read_calibration(calib);
    const auto frames = truth_of(panoptic);
    hpe::GeometryOptions o;
    o.min_cameras = o.max_cameras = cameras;
    o.repeats = repeats;
    o.synthetic.noise_px = 1;
    const hpe::GeometryRow clean = hpe::evaluate_geometry(all, frames, o).back();
    o.synthetic.outlier_camera = 0;
    const hpe::GeometryRow outlier = hpe::evaluate_geometry(all, frames, o).back();
    const auto cams = hpe::spread(all, cameras);
    hpe::SyntheticOptions so;
    so.noise_px = 1;
    const auto [p50, p95] = master_ms(cams, frames, so, repeats);
    nlohmann::json out = {{"cameras", clean.camera_names},
                                {"frames", frames.size()},
                                {"repeats", repeats},
                                {"mpjpe_mm", clean.scores.mpjpe_mm},
                                {"pck_250", clean.scores.pck_250},
                                {"pck_150", clean.scores.pck_150},
                                {"worst_mm", clean.scores.worst_mm},
                                {"people_matched", clean.scores.people_matched},
                                {"people_true", clean.scores.people_true},
                                {"outlier_mpjpe_mm", outlier.scores.mpjpe_mm},
                                {"outlier_worst_3_cameras_mm", outlier.scores.worst_3_mm},
                                {"master_ms_p50", p50},
                                {"master_ms_p95", p95}};
    if (camera) {
      if (images.empty()) images = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
      std::fprintf(stderr, "hpe_bench: camera graph on %s, %d frames\n", images.c_str(), camera_frames);
      const CameraFigures every = camera_run(images, false, 2, 1, 1, camera_frames);
      const CameraFigures l2 = camera_run(images, false, 2, detect_every, pose_every, camera_frames);
      const CameraFigures l1 = camera_run(images, false, 1, detect_every, pose_every, camera_frames);
      const CameraFigures t2 = camera_run(images, true, 2, detect_every, pose_every, camera_frames);
      const CameraFigures t1 = camera_run(images, true, 1, detect_every, pose_every, camera_frames);
      out["camera_frames"] = camera_frames;
      out["camera_detect_every"] = detect_every;
      out["camera_pose_every"] = pose_every;
      out["camera_pose_passes_per_frame"] = static_cast<double>(l2.pose_passes) / std::max<std::size_t>(1, l2.frames.size());
      out["camera_fps_lightning"] = l2.fps;
      out["camera_fps_lightning_1t"] = l1.fps;
      out["camera_fps_thunder"] = t2.fps;
      out["camera_fps_thunder_1t"] = t1.fps;
      out["camera_fps_lightning_detect_every_frame"] = every.fps;
      out["camera_detector_ms_p50"] = every.ms_detect;
      out["camera_pose_ms_p50_lightning"] = l2.ms_pose;
      out["camera_pose_ms_p50_thunder"] = t2.ms_pose;
      out["camera_skeletons_per_frame"] = static_cast<double>(every.skeletons) / std::max<std::size_t>(1, every.frames.size());
      out["following_keypoints_within_10px"] = hpe::keypoint_agreement(every.frames, l2.frames, 10);
      out["following_keypoints_within_5px"] = hpe::keypoint_agreement(every.frames, l2.frames, 5);
    }
    if (json) {
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    std::printf("hpe master, %d Panoptic HD cameras, %zu frames of truth x %d draws, 1 px noise\n", cameras, frames.size(), repeats);
    std::printf("  MPJPE %.2f mm, PCK@250 %.3f, PCK@150 %.3f, worst joint %.1f mm, people %d/%d\n", clean.scores.mpjpe_mm, clean.scores.pck_250,
                clean.scores.pck_150, clean.scores.worst_mm, clean.scores.people_matched, clean.scores.people_true);
    std::printf("  one outlier camera: MPJPE %.2f mm, worst joint seen by 3+ cameras %.1f mm\n", outlier.scores.mpjpe_mm, outlier.scores.worst_3_mm);
    std::printf("  master per frame set: p50 %.3f ms, p95 %.3f ms (one thread)\n", p50, p95);
    if (camera)
      std::printf("  camera node (detector every %d frames, pose network every %d steps, 2 pose copies): lightning %.1f fps on 2 threads (%.1f on 1), thunder %.1f (%.1f); "
                  "following keeps %.1f %% of the keypoints within 10 px of the detector-on-every-frame run (%.1f fps)\n",
                  detect_every, pose_every, out["camera_fps_lightning"].get<double>(), out["camera_fps_lightning_1t"].get<double>(), out["camera_fps_thunder"].get<double>(),
                  out["camera_fps_thunder_1t"].get<double>(), 100 * out["following_keypoints_within_10px"].get<double>(),
                  out["camera_fps_lightning_detect_every_frame"].get<double>());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpe_bench: error: %s\n", e.what());
    return 1;
  }
}
