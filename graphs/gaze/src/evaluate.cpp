// mcpl gaze eval's gaze part (mcpl/gaze/evaluate.hpp).
#include "mcpl/gaze/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace mcpl::gaze {

namespace fs = std::filesystem;

namespace {

GazeErrors summarise(std::vector<double> e, std::size_t none) {
  GazeErrors g;
  g.frames = e.size();
  g.no_estimate = none;
  if (e.empty()) return g;
  std::sort(e.begin(), e.end());
  g.median_px = e[e.size() / 2];
  g.p95_px = e[std::min(e.size() - 1, e.size() * 95 / 100)];
  return g;
}

PipelineResult run_once(const PipelineOptions& o, int threads) {
  PipelineResult r;
  Graph g = build_gaze_graph(o, r);
  RunOptions ro;
  ro.executor = ExecutorKind::tbb;
  ro.threads = threads;
  const RunResult rr = run(g, ro);
  if (!rr.ok()) throw DeadlockError(*rr.deadlock);
  return r;
}

}  // namespace

GazeEvaluation evaluate_gaze(const PipelineOptions& o, const fs::path& truth_file, int threads, long skip) {
  const std::map<long, TruthRow> truth = read_truth_csv(truth_file);
  PipelineOptions with = o;
  with.reject_outliers = true;
  with.also_without_rejection = true;
  const PipelineResult a = run_once(with, threads);
  GazeTrack track = read_gaze_csv(o.gaze);
  GazeEvaluation ev;
  RecognitionScores& rs = ev.recognition;
  rs.ran = !a.classes.empty();
  rs.classes = a.classes;
  const std::size_t k = a.classes.size() + 1;
  rs.confusion.assign(k * k, 0);
  double iou_sum = 0, best_sum = 0;
  std::size_t boxed = 0, iou_good = 0;
  std::vector<double> ea, eb, el;
  std::size_t na = 0, nb = 0, nl = 0;
  std::optional<Fixation> last;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const long f = a.frames[i].frame;
    if (const auto g = fixation_at(track, f, a.width, a.height)) last = *g;
    const auto t = truth.find(f);
    if (t == truth.end() || f < skip) continue;
    ++ev.frames;
    const auto dist = [&](double x, double y) { return std::hypot(x - t->second.x, y - t->second.y); };
    if (a.frames[i].gaze) ea.push_back(dist(a.frames[i].gaze->first, a.frames[i].gaze->second));
    else ++na;
    if (a.frames[i].gaze_all) eb.push_back(dist(a.frames[i].gaze_all->first, a.frames[i].gaze_all->second));
    else ++nb;
    if (rs.ran) {
      const FrameResult& r = a.frames[i];
      ++rs.frames;
      const auto it = std::find(a.classes.begin(), a.classes.end(), t->second.cls);
      const std::size_t truth_cls = it == a.classes.end() ? a.classes.size() : static_cast<std::size_t>(it - a.classes.begin());
      if (r.cls < 0) {
        ++rs.no_estimate;
      } else {
        const auto got = static_cast<std::size_t>(r.cls);
        ++rs.confusion[truth_cls * k + got];
        rs.correct += got == truth_cls ? 1 : 0;
        if (got == a.classes.size()) {
          ++rs.rejected;
        } else {
          // IoU of the chosen box (half-open pixels) with the truth's box.
          const auto iou_of = [&t](const vision::PixelBox& b) {
            const double ix = std::max(0.0, std::min<double>(b.x1, t->second.x1) - std::max<double>(b.x0, t->second.x0));
            const double iy = std::max(0.0, std::min<double>(b.y1, t->second.y1) - std::max<double>(b.y0, t->second.y0));
            const double inter = ix * iy;
            const double uni = static_cast<double>(b.x1 - b.x0) * (b.y1 - b.y0) + (t->second.x1 - t->second.x0) * (t->second.y1 - t->second.y0) - inter;
            return uni > 0 ? inter / uni : 0.0;
          };
          const double iou = iou_of(r.box);
          double best = 0;
          for (const vision::PixelBox& p : r.boxes)
            best = std::max(best, iou_of({p.x0 + r.crop.x0, p.y0 + r.crop.y0, p.x1 + r.crop.x0, p.y1 + r.crop.y0}));
          best_sum += best;
          iou_sum += iou;
          iou_good += iou >= 0.5 ? 1 : 0;
          ++boxed;
        }
      }
    }
    if (last) el.push_back(dist(last->x, last->y));
    else ++nl;
  }
  if (rs.frames > 0) rs.accuracy = static_cast<double>(rs.correct) / static_cast<double>(rs.frames);
  if (boxed > 0) {
    rs.mean_iou = iou_sum / static_cast<double>(boxed);
    rs.iou50 = static_cast<double>(iou_good) / static_cast<double>(boxed);
    rs.best_iou = best_sum / static_cast<double>(boxed);
  }
  ev.ours = summarise(ea, na);
  ev.paper = summarise(eb, nb);
  ev.last_fixation = summarise(el, nl);
  return ev;
}

}  // namespace mcpl::gaze
