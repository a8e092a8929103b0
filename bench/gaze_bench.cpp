// gaze_bench: the gaze pipeline's speed on a generated sequence, with the recognition (the
// converted backbone and the committed CH 128 weights), beside the second seed paper's Table 9.
//   1 thread and 2 threads as fast as the frames can be read: throughput (fps_1t, fps_2t);
//   2 threads fed at 25 fps as the camera would: the sustained rate and the latency per frame
//   (source read to sink), and each stage's time per frame (its own work, p50 and p95);
//   all as mcpl gaze run runs the graph (the backbone in two copies), and the latency once more
//   with one backbone;
//   the KDE's worst case: the exact peak on windows scattered over the whole frame.
//   ./bench/gaze_bench [--json] [--frames N] [--seed S] [--channels CH] [--backbone F]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "mcpl/gaze/pipeline.hpp"
#include "mcpl/gazegen/sequence.hpp"
#include "mcpl/vision/kde.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mcpl;
using Clock = std::chrono::steady_clock;

double pct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct Run {
  gaze::PipelineResult r;
  double seconds = 0;
};

Run run_pipeline(gaze::PipelineOptions o, int threads, double pace) {
  o.pace_fps = pace;
  Run run;
  Graph g = gaze::build_gaze_graph(o, run.r);
  RunOptions ro;
  ro.executor = ExecutorKind::tbb;
  ro.threads = threads;
  const auto t0 = Clock::now();
  const RunResult rr = mcpl::run(g, ro);
  run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!rr.ok()) throw std::runtime_error("gaze_bench: the pipeline deadlocked");
  return run;
}

// The KDE's worst case: the paper's scattered windows (11 points anywhere in the frame).
double kde_worst_ms(int cases) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0, 1279), uy(0, 719);
  double worst = 0;
  for (int c = 0; c < cases; ++c) {
    vision::GazePoint<double> pts[16];
    for (int i = 0; i < 11; ++i) pts[i] = {ux(rng), uy(rng)};
    const auto t0 = Clock::now();
    vision::KdePeak<double> p = vision::kde_peak<double, 16, 24>(pts, 11, 1.0, 1280, 720);
    if (!p.exact) p = vision::kde_full_search<double, 16>(pts, 11, 1.0, 1280, 720);
    worst = std::max(worst, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!p.found) throw std::runtime_error("gaze_bench: no KDE peak");
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int frames = 100, channels = 128;
  std::uint64_t seed = 7;
  std::string backbone;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::max(10, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--channels") && i + 1 < argc) channels = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--backbone") && i + 1 < argc) backbone = argv[++i];
    else {
      std::fprintf(stderr, "gaze_bench: unknown option '%s' (--json, --frames N, --seed S, --channels CH, --backbone F)\n", argv[i]);
      return 1;
    }
  }
  try {
    const fs::path dir = fs::temp_directory_path() / ("mcpl_gaze_bench_" + std::to_string(::getpid()));
    struct RemoveOnExit {
      fs::path d;
      ~RemoveOnExit() {
        std::error_code ec;
        fs::remove_all(d, ec);
      }
    } remove_on_exit{dir};
    gazegen::SequenceOptions so;
    so.seed = seed;
    so.frames = frames;
    (void)gazegen::write_sequence(dir, so);
    gaze::PipelineOptions o;
    o.video = dir / "frames";
    o.gaze = dir / "gaze.csv";
    o.backbone = backbone.empty() ? dnn::default_backbone() : fs::path(backbone);
    o.weights = gaze::default_weights(channels);
    // The graph as mcpl gaze run runs it: the backbone in two copies (docs/gaze.md, "The
    // latency"); the plain graph once more at 25 fps to show what the copy buys.
    gaze::PipelineOptions plain = o;
    o.replicas["backbone"] = 2;
    std::fprintf(stderr, "gaze_bench: %d frames of 1280 x 720, CH %d; 1 thread ...\n", frames, channels);
    const Run one = run_pipeline(o, 1, 0);
    std::fprintf(stderr, "gaze_bench: 2 threads ...\n");
    const Run two = run_pipeline(o, 2, 0);
    std::fprintf(stderr, "gaze_bench: 2 threads at 25 fps ...\n");
    const Run paced = run_pipeline(o, 2, 25.0);
    std::fprintf(stderr, "gaze_bench: 2 threads at 25 fps, one backbone ...\n");
    const Run paced_plain = run_pipeline(plain, 2, 25.0);

    const auto fps = [](const Run& r) { return r.seconds > 0 ? static_cast<double>(r.r.frames.size()) / r.seconds : 0.0; };
    std::vector<double> latency, latency_plain;
    for (const auto& f : paced.r.frames) latency.push_back(f.ms_latency);
    for (const auto& f : paced_plain.r.frames) latency_plain.push_back(f.ms_latency);
    struct StageTimes {
      const char* name;
      double gaze::FrameResult::*ms;
      const char* paper;  // the paper's Table 9 modules it stands for
      double i5, hybrid;  // their Table 9 times (ms), i5 7300HQ and ZCU102 + ARM A53
    };
    const StageTimes stages[] = {
        {"frame_source", &gaze::FrameResult::ms_read, "(decoding, not in Table 9)", 0, 0},
        {"gaze_alignment", &gaze::FrameResult::ms_align, "SIFT + FLANN + homography + projection", 72.407 + 3.094 + 0.270 + 0.015, 7.407 + 18.223 + 2.359 + 0.089},
        {"noise_reduction", &gaze::FrameResult::ms_kde, "KDE estimation", 12.477, 126.672},
        {"proposals", &gaze::FrameResult::ms_propose, "bounding box generation", 0.424, 2.659},
        {"backbone", &gaze::FrameResult::ms_backbone, "ResNet-50", 89.952, 26.860},
        {"reduction_layer", &gaze::FrameResult::ms_reduce, "reduction layer", 0.645, 12.140},
        {"roi_heads", &gaze::FrameResult::ms_roi, "Faster R-CNN (ROI heads)", 3.356, 39.371},
        {"mil_aggregation", &gaze::FrameResult::ms_mil, "MIL aggregation", 0.142, 0.727},
    };
    nlohmann::json st = nlohmann::json::array();
    // A stage's time is one copy's work on a frame; its period, the time between the frames it
    // delivers, is that over its copies (what must stay under a frame's 40 ms at 25 fps).
    double worst_p95 = 0, worst_period = 0;
    for (const StageTimes& s : stages) {
      std::vector<double> v1, v2;
      for (const auto& f : one.r.frames) v1.push_back(f.*(s.ms));
      for (const auto& f : paced.r.frames) v2.push_back(f.*(s.ms));
      const auto it = o.replicas.find(s.name);
      const std::size_t copies = it == o.replicas.end() ? 1 : it->second;
      worst_p95 = std::max(worst_p95, pct(v2, 0.95));
      worst_period = std::max(worst_period, pct(v2, 0.95) / static_cast<double>(copies));
      st.push_back({{"name", s.name}, {"copies", copies}, {"ms_p50", pct(v2, 0.5)}, {"ms_p95", pct(v2, 0.95)},
                    {"period_ms_p95", pct(v2, 0.95) / static_cast<double>(copies)}, {"ms_p50_1t", pct(v1, 0.5)}, {"ms_p95_1t", pct(v1, 0.95)},
                    {"paper_modules", s.paper}, {"paper_i5_ms", s.i5}, {"paper_hybrid_ms", s.hybrid}});
    }
    std::vector<double> kde_in_run;
    for (const auto& f : paced.r.frames) kde_in_run.push_back(f.ms_kde);
    const double kde_worst = std::max(kde_worst_ms(300), *std::max_element(kde_in_run.begin(), kde_in_run.end()));
    const nlohmann::json out = {{"frames", frames},
                                {"channels", channels},
                                {"fps_1t", fps(one)},
                                {"fps_2t", fps(two)},
                                {"fps_2t_paced_25", fps(paced)},
                                {"latency_ms_p50", pct(latency, 0.5)},
                                {"latency_ms_p95", pct(latency, 0.95)},
                                {"latency_ms_max", pct(latency, 1.0)},
                                {"replicas", {{"backbone", 2}}},
                                {"one_backbone", {{"fps_2t_paced_25", fps(paced_plain)},
                                                  {"latency_ms_p50", pct(latency_plain, 0.5)},
                                                  {"latency_ms_p95", pct(latency_plain, 0.95)},
                                                  {"latency_ms_max", pct(latency_plain, 1.0)}}},
                                {"kde_worst_ms", kde_worst},
                                {"stage_ms_p95_worst", worst_p95},
                                {"stage_period_ms_p95_worst", worst_period},
                                {"stages", st},
                                {"paper_total_ms", {{"i5", 182.782}, {"hybrid", 236.507}}}};
    if (json) {
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    std::printf("gaze pipeline, %d frames of 1280 x 720, CH %d\n", frames, channels);
    std::printf("  throughput: %.1f fps on 1 thread, %.1f fps on 2 threads; fed at 25 fps: %.1f fps sustained\n", fps(one), fps(two), fps(paced));
    std::printf("  latency (source read to sink, fed at 25 fps): p50 %.1f ms, p95 %.1f ms (one backbone copy: p50 %.1f ms, p95 %.1f ms)\n", pct(latency, 0.5),
                pct(latency, 0.95), pct(latency_plain, 0.5), pct(latency_plain, 0.95));
    std::printf("  KDE worst case %.3f ms\n", kde_worst);
    std::printf("  %-16s %9s %9s %9s   %-40s %9s %9s\n", "stage", "p50 ms", "p95 ms", "p50 1t", "paper (Table 9)", "i5 ms", "hybrid ms");
    for (const auto& s : st)
      std::printf("  %-16s %9.2f %9.2f %9.2f   %-40s %9.3f %9.3f\n", s["name"].get<std::string>().c_str(), s["ms_p50"].get<double>(), s["ms_p95"].get<double>(),
                  s["ms_p50_1t"].get<double>(), s["paper_modules"].get<std::string>().c_str(), s["paper_i5_ms"].get<double>(), s["paper_hybrid_ms"].get<double>());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaze_bench: error: %s\n", e.what());
    return 1;
  }
}
