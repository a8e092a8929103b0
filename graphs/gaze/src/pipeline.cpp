// The gaze pipeline's graph (mcpl/gaze/pipeline.hpp): each module of the paper's Fig. 2 a
// process, each frame a token.
#include "mcpl/gaze/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "mcpl/dnn/recognition_head.hpp"
#include "mcpl/vision/frame_reader.hpp"
#include "mcpl/vision/gaze_clusters.hpp"
#include "mcpl/vision/kde.hpp"

namespace mcpl::gaze {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

constexpr int kMaxPoints = hls_region::kMaxPoints;  // the newest aligned points the kernel takes

using vision::FrameReader;

struct FrameToken {
  long frame = 0;
  cv::Mat image;
  std::optional<cv::Point2d> fixation;
  Clock::time_point read_at;
  double ms_read = 0;
};

struct AlignedToken {
  long frame = 0;
  cv::Mat image;
  std::vector<cv::Point2d> points;
  bool fixation = false, restarted = false;
  std::string why;
  Clock::time_point read_at;
  double ms_read = 0, ms_align = 0;
  double ms_sift = 0, ms_match = 0, ms_homography = 0, ms_project = 0;
};

struct EstimateToken {
  AlignedToken a;
  std::optional<std::pair<int, int>> gaze, gaze_all;
  int used = 0, rejected = 0;
  std::vector<std::pair<double, double>> kept, dropped;  // the aligned points, by the rejection's verdict
  double ms_kde = 0;
  Points<double> kernel_in = zeroed<Points<double>>();  // what the kernel read (quantised)
  Estimate<double> kernel_out = zeroed<Estimate<double>>();
};

struct Source : Process {
  Out<FrameToken> out{this, "out"};
  std::shared_ptr<FrameReader> reader;
  GazeTrack track;
  int max_frames;
  double pace_fps;
  PipelineResult* result;
  Source(std::shared_ptr<FrameReader> r, GazeTrack t, int m, double pace, PipelineResult* res)
      : reader(std::move(r)), track(std::move(t)), max_frames(m), pace_fps(pace), result(res) {}
  std::string kind() const override { return "frame_source"; }
  Task run() override {
    long f = 0;
    const Clock::time_point start = Clock::now();
    for (;; ++f) {
      if (max_frames > 0 && f >= max_frames) break;
      if (pace_fps > 0) {
        // Frame f is due f / fps after the first; until then every other stage runs first.
        const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(static_cast<double>(f) / pace_fps));
        while (Clock::now() < due) {
          if (due - Clock::now() > std::chrono::milliseconds(1)) std::this_thread::sleep_for(std::chrono::microseconds(300));
          co_await yield();
        }
      }
      FrameToken t;
      t.read_at = Clock::now();
      t.image = reader->next();
      if (t.image.empty()) break;
      t.frame = f;
      if (const auto g = fixation_at(track, f, t.image.cols, t.image.rows)) t.fixation = cv::Point2d(g->x, g->y);
      t.ms_read = ms_between(t.read_at, Clock::now());
      co_await out.write(std::move(t));
    }
    std::size_t beyond = 0;
    for (const auto& kv : track.frames)
      if (kv.first >= f) ++beyond;
    result->gaze_beyond = beyond;
    result->gaze_outside = track.outside;
  }
};

struct Align : Process {
  In<FrameToken> in{this, "in"};
  Out<AlignedToken> out{this, "out"};
  vision::GazeAligner aligner;
  Align(const vision::AlignmentOptions& o, cv::Size frame) : aligner(o) { aligner.warm_up(frame); }
  std::string kind() const override { return "gaze_alignment"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      const auto t0 = Clock::now();
      const vision::AlignmentStep s = aligner.push(t->image, t->fixation);
      AlignedToken a;
      a.frame = t->frame;
      a.image = t->image;
      a.points = s.points;
      a.fixation = t->fixation.has_value();
      a.restarted = s.restarted;
      a.why = s.why;
      a.read_at = t->read_at;
      a.ms_read = t->ms_read;
      a.ms_align = ms_between(t0, Clock::now());
      a.ms_sift = s.ms_sift;
      a.ms_match = s.ms_match;
      a.ms_homography = s.ms_homography;
      a.ms_project = s.ms_project;
      co_await out.write(std::move(a));
    }
  }
};

struct NoiseReduction : Process {
  In<AlignedToken> in{this, "in"};
  Out<EstimateToken> out{this, "out"};
  PipelineOptions o;
  Config<double> config, config_all;  // with the rejection as asked, and without
  NoiseReduction(const PipelineOptions& opts, int w, int h)
      : o(opts),
        config(kernel_config(o.numeric, o.bandwidth_px, o.cluster_radius_px, o.reject_outliers, w, h)),
        config_all(kernel_config(o.numeric, o.bandwidth_px, o.cluster_radius_px, false, w, h)) {}
  std::string kind() const override { return "noise_reduction"; }

  // The kernel's estimate; where it could not prove its peak (h too wide for its radius), the
  // paper's search of the kept points' box, on the CPU only.
  std::optional<std::pair<int, int>> peak(const Config<double>& c, const Points<double>& pts, Estimate<double>& e) const {
    e = run_reduce_noise(o.numeric, c, pts);
    if (e.found) return std::make_pair(e.x, e.y);
    if (e.exact || e.used == 0) return std::nullopt;
    vision::GazePoint<double> kept[hls_region::kMaxPoints];
    int m = 0;
    for (int i = 0; i < pts.count; ++i)
      if (e.kept[i]) kept[m++] = pts.p[i];
    const vision::KdePeak<double> pk = vision::kde_full_search<double, hls_region::kMaxPoints>(kept, m, c.bandwidth, c.width, c.height);
    if (!pk.found) return std::nullopt;
    return std::make_pair(pk.x, pk.y);
  }

  Task run() override {
    while (auto a = co_await in.read()) {
      const auto t0 = Clock::now();
      EstimateToken e;
      // The newest points when the window holds more than the kernel takes.
      Points<double> pts = zeroed<Points<double>>();
      const std::size_t first = a->points.size() > static_cast<std::size_t>(kMaxPoints) ? a->points.size() - kMaxPoints : 0;
      for (std::size_t i = first; i < a->points.size(); ++i) pts.p[pts.count++] = {a->points[i].x, a->points[i].y};
      pts = quantised(o.numeric, pts);
      if (o.also_without_rejection) {
        Estimate<double> all;
        e.gaze_all = peak(config_all, pts, all);
      }
      e.gaze = peak(config, pts, e.kernel_out);
      for (int i = 0; i < pts.count; ++i) {
        if (e.kernel_out.outside[i]) continue;  // carried out of the frame
        (e.kernel_out.kept[i] ? e.kept : e.dropped).emplace_back(a->points[first + static_cast<std::size_t>(i)].x, a->points[first + static_cast<std::size_t>(i)].y);
      }
      e.used = e.kernel_out.used;
      e.rejected = e.kernel_out.rejected;
      e.kernel_in = pts;
      e.ms_kde = ms_between(t0, Clock::now());
      e.a = std::move(*a);
      co_await out.write(std::move(e));
    }
  }
};

// A frame through the recognition stages: its result so far, the crop, and what each stage adds.
struct RecognitionToken {
  FrameResult r;
  cv::Mat crop;                 // a view of the frame
  dnn::FeatureMap map;          // the backbone's, then the reduction layer's
  std::vector<dnn::Box> boxes;  // the proposals in the backbone input's pixels
  dnn::RowMatrix scores;        // the ROI heads' y(b, c)
};

struct Propose : Process {
  In<EstimateToken> in{this, "in"};
  Out<RecognitionToken> out{this, "out"};
  PipelineOptions o;
  Config<double> config;
  Propose(const PipelineOptions& opts, int w, int h) : o(opts), config(kernel_config(o.numeric, o.bandwidth_px, o.cluster_radius_px, o.reject_outliers, w, h)) {}
  std::string kind() const override { return "proposals"; }
  Task run() override {
    while (auto e = co_await in.read()) {
      const auto t0 = Clock::now();
      FrameResult r;
      r.frame = e->a.frame;
      r.gaze = e->gaze;
      r.gaze_all = e->gaze_all;
      r.points = std::move(e->kept);
      r.dropped_points = std::move(e->dropped);
      r.points_used = e->used;
      r.points_rejected = e->rejected;
      r.restarted = e->a.restarted;
      r.why = e->a.why;
      r.fixation = e->a.fixation;
      r.ms_read = e->a.ms_read;
      r.ms_align = e->a.ms_align;
      r.ms_sift = e->a.ms_sift;
      r.ms_match = e->a.ms_match;
      r.ms_homography = e->a.ms_homography;
      r.ms_project = e->a.ms_project;
      r.ms_kde = e->ms_kde;
      RecognitionToken t;
      // The kernel's boxes around its estimate; around the CPU's search's when only that found one.
      Estimate<double> k = e->kernel_out;
      if (r.gaze && !k.found) {
        k.found = 1;
        k.x = r.gaze->first;
        k.y = r.gaze->second;
      }
      const Proposals p = run_propose(o.numeric, config, k);
      if (o.record_kernels) {
        Result<double> written = zeroed<Result<double>>();
        written.estimate = e->kernel_out;
        written.proposals = e->kernel_out.found ? p : run_propose(o.numeric, config, e->kernel_out);
        o.record_kernels(r.frame, e->kernel_in, written);
      }
      if (p.found) {
        r.crop = p.crop;
        r.boxes.assign(p.boxes, p.boxes + vision::kProposals);
        t.crop = e->a.image(cv::Rect(r.crop.x0, r.crop.y0, r.crop.x1 - r.crop.x0, r.crop.y1 - r.crop.y0));
      }
      r.ms_propose = ms_between(t0, Clock::now());
      r.read_at = e->a.read_at;
      t.r = std::move(r);
      co_await out.write(std::move(t));
    }
  }
};

// The backbone on the crop (resized to its input side), and the proposals scaled to match.
struct BackboneStage : Process {
  In<RecognitionToken> in{this, "in"};
  Out<RecognitionToken> out{this, "out"};
  dnn::Backbone net;
  BackboneStage(const fs::path& onnx, const dnn::BackboneOptions& o) : net(onnx, o) {
    // A network's first pass sets it up (buffers, repacked weights) and takes several times a
    // pass's time: done here, while the graph is built, not on the first frame, whose latency
    // would otherwise hold up every frame behind it.
    (void)net.forward(cv::Mat(o.input_side, o.input_side, CV_8UC3, cv::Scalar(128, 128, 128)));
  }
  std::string kind() const override { return "backbone"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      const auto t0 = Clock::now();
      if (!t->crop.empty()) {
        t->map = net.forward(t->crop);
        const float sx = static_cast<float>(net.options().input_side) / static_cast<float>(t->crop.cols);
        const float sy = static_cast<float>(net.options().input_side) / static_cast<float>(t->crop.rows);
        t->boxes.clear();
        for (const vision::PixelBox& b : t->r.boxes)
          t->boxes.push_back({static_cast<float>(b.x0) * sx, static_cast<float>(b.y0) * sy, static_cast<float>(b.x1) * sx, static_cast<float>(b.y1) * sy});
        t->crop.release();  // the frame's pixels are no longer needed downstream
      }
      t->r.ms_backbone = ms_between(t0, Clock::now());
      co_await out.write(std::move(*t));
    }
  }
};

struct ReductionStage : Process {
  In<RecognitionToken> in{this, "in"};
  Out<RecognitionToken> out{this, "out"};
  std::shared_ptr<const dnn::HeadWeights> w;
  explicit ReductionStage(std::shared_ptr<const dnn::HeadWeights> weights) : w(std::move(weights)) {}
  std::string kind() const override { return "reduction_layer"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      const auto t0 = Clock::now();
      if (!t->boxes.empty()) t->map = dnn::reduce(*w, t->map);
      t->r.ms_reduce = ms_between(t0, Clock::now());
      co_await out.write(std::move(*t));
    }
  }
};

struct RoiHeadsStage : Process {
  In<RecognitionToken> in{this, "in"};
  Out<RecognitionToken> out{this, "out"};
  std::shared_ptr<const dnn::HeadWeights> w;
  explicit RoiHeadsStage(std::shared_ptr<const dnn::HeadWeights> weights) : w(std::move(weights)) {}
  std::string kind() const override { return "roi_heads"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      const auto t0 = Clock::now();
      if (!t->boxes.empty()) {
        t->scores = dnn::roi_heads(*w, t->map, t->boxes);
        t->map = dnn::FeatureMap{};
      }
      t->r.ms_roi = ms_between(t0, Clock::now());
      co_await out.write(std::move(*t));
    }
  }
};

struct MilStage : Process {
  In<RecognitionToken> in{this, "in"};
  Out<RecognitionToken> out{this, "out"};
  float gamma;
  explicit MilStage(float g) : gamma(g) {}
  std::string kind() const override { return "mil_aggregation"; }
  Task run() override {
    while (auto t = co_await in.read()) {
      const auto t0 = Clock::now();
      if (t->scores.rows() > 0) {
        const dnn::Recognition rec = dnn::mil(t->scores, gamma);
        FrameResult& r = t->r;
        r.cls = rec.cls;
        r.probabilities = rec.probabilities;
        const vision::PixelBox& b = r.boxes[static_cast<std::size_t>(rec.box)];
        r.box = {b.x0 + r.crop.x0, b.y0 + r.crop.y0, b.x1 + r.crop.x0, b.y1 + r.crop.y0};
      }
      t->r.ms_mil = ms_between(t0, Clock::now());
      co_await out.write(std::move(*t));
    }
  }
};

struct Sink : Process {
  In<RecognitionToken> in{this, "in"};
  PipelineResult* out;
  std::function<void(std::size_t, double)> progress;
  std::size_t every;
  Sink(PipelineResult* r, std::function<void(std::size_t, double)> p, std::size_t e) : out(r), progress(std::move(p)), every(e == 0 ? 1 : e) {}
  std::string kind() const override { return "sink"; }
  Task run() override {
    Clock::time_point first{};
    while (auto t = co_await in.read()) {
      const Clock::time_point now = Clock::now();
      if (out->frames.empty()) first = now;
      FrameResult& r = t->r;
      r.ms_latency = ms_between(r.read_at, now);
      out->frames.push_back(std::move(r));
      if (progress && out->frames.size() % every == 0) progress(out->frames.size(), ms_between(first, now) / 1000);
    }
  }
};

}  // namespace

Graph build_gaze_graph(const PipelineOptions& o, PipelineResult& out) {
  if (!(o.bandwidth_px > 0)) throw std::invalid_argument("gaze pipeline: the KDE bandwidth must be positive");
  if (!(o.pace_fps >= 0)) throw std::invalid_argument("gaze pipeline: the pace must be a rate >= 0 (0: as fast as frames can be read)");
  if (!(o.cluster_radius_px > 0)) throw std::invalid_argument("gaze pipeline: the cluster radius must be positive");
  if (o.alignment.window > kMaxPoints) throw std::invalid_argument("gaze pipeline: the window holds at most " + std::to_string(kMaxPoints) + " frames");
  if (o.backbone.empty() != o.weights.empty())
    throw std::invalid_argument("gaze pipeline: recognition needs both a backbone and the head's weights");
  // The recognition's files are checked before anything runs: a backbone that does not load or
  // does not fit the weights stops here with the file named.
  std::shared_ptr<const dnn::HeadWeights> weights;
  dnn::BackboneOptions backbone_options;
  if (!o.weights.empty()) {
    auto w = std::make_shared<dnn::HeadWeights>(dnn::load_head(o.weights));
    backbone_options.input_side = w->input_side;
    backbone_options.scale = w->input_scale;
    for (int k = 0; k < 3; ++k) backbone_options.mean[k] = w->input_mean[k];
    const dnn::Backbone probe(o.backbone, backbone_options);
    if (probe.channels() != w->in_channels)
      throw dnn::BackboneError(o.backbone.string() + ": gives " + std::to_string(probe.channels()) + " channels; the weights " + o.weights.string() +
                               " were trained on " + std::to_string(w->in_channels) + " (train them on this backbone: mcpl gaze train --backbone FILE)");
    out.classes = w->classes;
    weights = std::move(w);
  }
  GazeTrack track = read_gaze_csv(o.gaze);
  // The first frame gives the size; the reader starts again for the graph.
  {
    FrameReader probe(o.video);
    const cv::Mat first = probe.next();
    if (first.empty()) throw std::runtime_error(o.video.string() + ": no frame could be read");
    out.width = first.cols;
    out.height = first.rows;
  }
  if (const std::string why = kernel_problem(o.numeric, o.bandwidth_px, o.cluster_radius_px, out.width, out.height); !why.empty())
    throw std::invalid_argument("gaze pipeline: --numeric " + to_string(o.numeric) + ": " + why);
  auto reader = std::make_shared<FrameReader>(o.video);
  GraphBuilder b("gaze");
  auto& source = b.add<Source>("frame_source", reader, std::move(track), o.max_frames, o.pace_fps, &out);
  auto& align = b.add<Align>("gaze_alignment", o.alignment, cv::Size(out.width, out.height));
  for (const auto& [name, k] : o.replicas) {
    const auto& ok = replicable_stages();
    if (std::find(ok.begin(), ok.end(), name) == ok.end())
      throw std::invalid_argument("gaze pipeline: '" + name + "' cannot be replicated (replicable: noise_reduction, proposals, backbone, reduction_layer, roi_heads, mil_aggregation)");
    if (k < 1 || k > 16) throw std::invalid_argument("gaze pipeline: " + name + " replicated " + std::to_string(k) + " times (1 to 16)");
    if (!weights && name != "noise_reduction" && name != "proposals") throw std::invalid_argument("gaze pipeline: '" + name + "' is a recognition stage, and the recognition is off");
  }
  const auto copies = [&](const std::string& name) {
    const auto it = o.replicas.find(name);
    return it == o.replicas.end() ? std::size_t{1} : it->second;
  };
  const DepthOf depth = [&o](const PortBase&) { return o.depth; };
  auto kde = replicate<NoiseReduction>(b, "noise_reduction", copies("noise_reduction"), depth, o, out.width, out.height);
  auto propose = replicate<Propose>(b, "proposals", copies("proposals"), depth, o, out.width, out.height);
  auto& sink = b.add<Sink>("sink", &out, o.progress, o.progress_every);
  b.connect(source.out, align.in, o.depth);
  b.connect(align.out, kde.in, o.depth);
  b.connect(kde.out, propose.in, o.depth);
  if (weights) {
    auto backbone = replicate<BackboneStage>(b, "backbone", copies("backbone"), depth, o.backbone, backbone_options);
    auto reduction = replicate<ReductionStage>(b, "reduction_layer", copies("reduction_layer"), depth, weights);
    auto heads = replicate<RoiHeadsStage>(b, "roi_heads", copies("roi_heads"), depth, weights);
    auto mil = replicate<MilStage>(b, "mil_aggregation", copies("mil_aggregation"), depth, weights->gamma);
    b.connect(propose.out, backbone.in, o.depth);
    b.connect(backbone.out, reduction.in, o.depth);
    b.connect(reduction.out, heads.in, o.depth);
    b.connect(heads.out, mil.in, o.depth);
    b.connect(mil.out, sink.in, o.depth);
  } else {
    b.connect(propose.out, sink.in, o.depth);
  }
  return std::move(b).build();
}

cv::Mat read_frame(const fs::path& video, long index) {
  FrameReader r(video);
  cv::Mat m;
  for (long i = 0; i <= index; ++i) {
    m = r.next();
    if (m.empty()) throw std::runtime_error(video.string() + ": has no frame " + std::to_string(index));
  }
  return m;
}

const std::vector<std::string>& replicable_stages() {
  static const std::vector<std::string> s = {"noise_reduction", "proposals", "backbone", "reduction_layer", "roi_heads", "mil_aggregation"};
  return s;
}

fs::path default_weights(int channels) { return fs::path(MCPL_SOURCE_DIR) / "data/gaze/heads" / ("head-ch" + std::to_string(channels) + ".bin"); }

std::string frame_json(const FrameResult& r, const std::vector<std::string>& classes) {
  nlohmann::json j;
  j["frame"] = r.frame;
  j["gaze"] = r.gaze ? nlohmann::json::array({r.gaze->first, r.gaze->second}) : nlohmann::json(nullptr);
  j["points_used"] = r.points_used;
  j["points_rejected"] = r.points_rejected;
  if (r.gaze) {
    j["crop"] = {r.crop.x0, r.crop.y0, r.crop.x1, r.crop.y1};
    nlohmann::json boxes = nlohmann::json::array();
    for (const vision::PixelBox& q : r.boxes) boxes.push_back({q.x0 + r.crop.x0, q.y0 + r.crop.y0, q.x1 + r.crop.x0, q.y1 + r.crop.y0});
    j["proposals"] = boxes;
  }
  if (!classes.empty()) {
    const bool ran = r.cls >= 0;
    const bool rejected = ran && r.cls == static_cast<int>(classes.size());
    j["class"] = !ran ? nlohmann::json(nullptr) : nlohmann::json(rejected ? std::string(rejection_name()) : classes[static_cast<std::size_t>(r.cls)]);
    j["box"] = ran && !rejected ? nlohmann::json::array({r.box.x0, r.box.y0, r.box.x1, r.box.y1}) : nlohmann::json(nullptr);
    if (ran) {
      nlohmann::json p = nlohmann::json::object();
      for (std::size_t c = 0; c < r.probabilities.size(); ++c) p[c < classes.size() ? classes[c] : std::string(rejection_name())] = r.probabilities[c];
      j["probabilities"] = p;
    } else {
      j["probabilities"] = nullptr;
    }
  }
  if (r.restarted) j["alignment_restarted"] = r.why;
  j["ms"] = {{"read", r.ms_read},   {"align", r.ms_align},       {"sift", r.ms_sift},  {"flann", r.ms_match},
             {"homography", r.ms_homography}, {"projection", r.ms_project}, {"kde", r.ms_kde}, {"propose", r.ms_propose}};
  if (!classes.empty()) {
    j["ms"]["backbone"] = r.ms_backbone;
    j["ms"]["reduction"] = r.ms_reduce;
    j["ms"]["roi_heads"] = r.ms_roi;
    j["ms"]["mil"] = r.ms_mil;
  }
  j["ms"]["latency"] = r.ms_latency;
  return j.dump();
}

}  // namespace mcpl::gaze
