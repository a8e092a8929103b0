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

std::map<long, TruthRow> read_truth_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw GazeFileError(file.string() + ": cannot open the truth file");
  std::string line;
  std::size_t n = 0;
  std::map<long, TruthRow> t;
  const auto where = [&] { return file.string() + ":" + std::to_string(n) + ": "; };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (n == 1) {
      if (line != "frame,x,y,class,x0,y0,x1,y1") throw GazeFileError(where() + "the header must be 'frame,x,y,class,x0,y0,x1,y1'");
      continue;
    }
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string v;
    while (std::getline(s, v, ',')) f.push_back(v);
    if (f.size() != 8) throw GazeFileError(where() + "expected 8 fields, found " + std::to_string(f.size()));
    char* end = nullptr;
    const long frame = std::strtol(f[0].c_str(), &end, 10);
    if (f[0].empty() || *end || frame < 0) throw GazeFileError(where() + "frame '" + f[0] + "' is not a whole number >= 0");
    double num[6];
    const int at[6] = {1, 2, 4, 5, 6, 7};
    for (int k = 0; k < 6; ++k) {
      const std::string& x = f[static_cast<std::size_t>(at[k])];
      num[k] = std::strtod(x.c_str(), &end);
      if (x.empty() || *end || !std::isfinite(num[k])) throw GazeFileError(where() + "'" + x + "' is not a finite number");
    }
    t[frame] = TruthRow{num[0], num[1], f[3], num[2], num[3], num[4], num[5]};
  }
  if (n == 0) throw GazeFileError(file.string() + ": empty: a truth file starts with its header");
  return t;
}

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
  PipelineOptions with = o, without = o;
  with.reject_outliers = true;
  without.reject_outliers = false;
  const PipelineResult a = run_once(with, threads), b = run_once(without, threads);
  GazeTrack track = read_gaze_csv(o.gaze);
  GazeEvaluation ev;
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
    if (b.frames[i].gaze) eb.push_back(dist(b.frames[i].gaze->first, b.frames[i].gaze->second));
    else ++nb;
    if (last) el.push_back(dist(last->x, last->y));
    else ++nl;
  }
  ev.ours = summarise(ea, na);
  ev.paper = summarise(eb, nb);
  ev.last_fixation = summarise(el, nl);
  return ev;
}

}  // namespace mcpl::gaze
