// `mcpl gaze partition` (partition.hpp): the modules' PS and PL times, every assignment of the
// PL-capable ones evaluated against the targets, the text, the JSON and the picture.
#include "mcpl/gaze/partition.hpp"

#include "mcpl/io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/vision/kde.hpp"

namespace fs = std::filesystem;

namespace mcpl::gaze {

namespace {

struct Stats {
  double mean = 0, p95 = 0;
  long n = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.n = static_cast<long>(v.size());
  s.mean = sum / static_cast<double>(v.size());
  s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())) - 1))];
  return s;
}

// The paper's Table 9 (ms, ResNet-50 at CH 128): i5 7300HQ, ARM A53, FPGA + ARM A53; whether
// Tables 1-2 put the module on the FPGA; the bytes a module reads from memory and writes back
// when it is on the PL beside a PS neighbour (an estimate where the paper gives none: 100 SIFT
// keypoints of 128 + 16 bytes and their matches; our backbone's 14 x 14 x 528 floats, a CH 128
// reduction, 9 boxes x 7 scores). SIFT's input, the grey frame, is set from the run's size.
struct PaperRow {
  const char* name;
  const char* stage;
  double i5, a53, hybrid;
  bool on_fpga;
  double in_bytes, out_bytes;
};
const PaperRow kRows[] = {
    {"SIFT", "gaze_alignment", 72.407, 865.499, 7.407, true, 0, 100 * 144.0},
    {"FLANN matcher", "gaze_alignment", 3.094, 18.223, 18.223, false, 2 * 100 * 144.0, 100 * 16.0},
    {"Homography estimation", "gaze_alignment", 0.270, 2.359, 2.359, false, 100 * 16.0, 72},
    {"Gaze point projection", "gaze_alignment", 0.015, 0.089, 0.089, false, 10 * 72 + 10 * 16.0, 16 * 16.0 + 4},
    {"KDE estimation", "noise_reduction", 12.477, 126.672, 126.672, false, 16 * 16.0 + 4, 64 + 32},
    {"Bounding Box generation", "proposals", 0.424, 2.659, 2.659, false, 64, 10 * 16.0},
    {"Backbone", "backbone", 89.952, 1800.327, 26.860, true, 300 * 300 * 3.0, 14 * 14 * 528 * 4.0},
    {"Reduction Layer", "reduction_layer", 0.645, 12.140, 12.140, false, 14 * 14 * 528 * 4.0, 14 * 14 * 128 * 4.0},
    {"ROI heads (Faster R-CNN)", "roi_heads", 3.356, 39.371, 39.371, false, 14 * 14 * 128 * 4.0 + 9 * 16.0, 9 * 7 * 4.0},
    {"MIL Aggregation", "mil_aggregation", 0.142, 0.727, 0.727, false, 9 * 7 * 4.0, 7 * 4.0},
};
constexpr std::size_t kModules = sizeof(kRows) / sizeof(kRows[0]);

// A frame's time in module i, and whether the module ran on it (the recognition runs only on
// frames with an estimate).
double ms_of(const FrameResult& f, std::size_t i) {
  const double v[kModules] = {f.ms_sift, f.ms_match, f.ms_homography, f.ms_project, f.ms_kde, f.ms_propose, f.ms_backbone, f.ms_reduce, f.ms_roi, f.ms_mil};
  return v[i];
}
bool ran(const FrameResult& f, std::size_t i) {
  if (i >= 6) return !f.probabilities.empty();
  if (i == 5) return f.gaze.has_value();
  return ms_of(f, i) > 0;
}

std::string fmt(double v, int prec = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

}  // namespace

std::string Assignment::label(const std::vector<ModuleTime>& m) const {
  std::string s;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (on_pl[i]) s += (s.empty() ? "" : " + ") + m[i].name;
  return s.empty() ? "all on the PS" : s + " on the PL";
}

std::vector<ModuleTime> module_times(const PipelineResult& run, const PipelineOptions& o, const PartitionOptions& p, double* kde_cycles_p95) {
  std::vector<ModuleTime> out;
  // The model of the lowered noise reduction (docs/gaze.md): the KDE's pixels x terms at one
  // term a cycle (the exp and the accumulation pipelined), the clustering's n^3 comparisons at
  // most, the points read one a cycle and the pipelines' fill; the proposals, 9 boxes and a fill.
  std::vector<double> kde_cycles, propose_cycles;
  for (const FrameResult& f : run.frames) {
    const int n_in = static_cast<int>(f.points.size() + f.dropped_points.size());
    if (n_in == 0) continue;
    vision::GazePoint<double> pts[hls_region::kMaxPoints];
    int n = 0;
    for (const auto& [x, y] : f.points)
      if (n < hls_region::kMaxPoints) pts[n++] = {x, y};
    double cycles = 17 + 40;  // the count and 16 points in; the exp's and the adder's fill
    if (o.reject_outliers) cycles += static_cast<double>(n_in) * n_in * n_in;
    if (n > 0) {
      const vision::KdePeak<double> pk = vision::kde_peak<double, hls_region::kMaxPoints, hls_region::kMaxR>(pts, n, o.bandwidth_px, run.width, run.height);
      cycles += static_cast<double>(pk.evaluated) * n;
    }
    kde_cycles.push_back(cycles);
    propose_cycles.push_back(hls_region::kProposals + 20);
  }
  const Stats kc = stats(kde_cycles), pc = stats(propose_cycles);
  if (kde_cycles_p95) *kde_cycles_p95 = kc.p95;
  const double cycle_ms = 1e-3 / p.pl_clock_mhz;
  for (std::size_t i = 0; i < kModules; ++i) {
    const PaperRow& row = kRows[i];
    ModuleTime m;
    m.name = row.name;
    m.stage = row.stage;
    m.paper_i5 = row.i5;
    m.paper_a53 = row.a53;
    m.paper_hybrid = row.hybrid;
    m.paper_pl = row.on_fpga;
    m.in_bytes = i == 0 ? static_cast<double>(run.width) * run.height : row.in_bytes;
    m.out_bytes = row.out_bytes;
    std::vector<double> v;
    for (const FrameResult& f : run.frames)
      if (ran(f, i)) v.push_back(ms_of(f, i));
    const Stats s = stats(v);
    if (p.ps_a53) {
      if (i == 4) {  // ours is the bounded search, not the paper's: our time, scaled as the paper's i5 -> A53
        m.ps_mean_ms = s.mean * row.a53 / row.i5;
        m.ps_p95_ms = s.p95 * row.a53 / row.i5;
        m.ps_source = "measured here x " + fmt(row.a53 / row.i5, 2) + " (the paper's A53 / i5 on this row)";
      } else {
        m.ps_mean_ms = m.ps_p95_ms = row.a53;
        m.ps_source = "paper Table 9, ARM A53";
      }
    } else {
      m.ps_mean_ms = s.mean;
      m.ps_p95_ms = s.p95;
      m.ps_source = "measured here (" + std::to_string(s.n) + " frames)";
    }
    if (i == 0 || i == 6) {
      m.pl_ms = row.hybrid;
      m.pl_source = i == 0 ? "paper Table 9, FPGA column (its SIFT core [5])" : "paper Table 9, FPGA column (ResNet-50 on the ZCU102)";
    } else if (i == 4) {
      m.pl_ms = kc.p95 * cycle_ms;
      m.pl_source = "model of the lowered region: " + fmt(kc.p95, 0) + " cycles p95 at " + fmt(p.pl_clock_mhz, 0) + " MHz";
    } else if (i == 5) {
      m.pl_ms = pc.p95 * cycle_ms;
      m.pl_source = "model of the lowered region: " + fmt(pc.p95, 0) + " cycles at " + fmt(p.pl_clock_mhz, 0) + " MHz";
    } else {
      m.pl_source = "no PL implementation";
    }
    out.push_back(m);
  }
  return out;
}

PartitionResult partition(std::vector<ModuleTime> modules, const PartitionOptions& p) {
  PartitionResult r;
  r.options = p;
  r.modules = std::move(modules);
  const std::size_t n = r.modules.size();
  std::vector<std::size_t> capable;
  for (std::size_t i = 0; i < n; ++i)
    if (r.modules[i].pl_ms) capable.push_back(i);
  const auto transfer = [&](double bytes) { return p.axi_setup_us * 1e-3 + bytes / (p.axi_gb_per_s * 1e9) * 1e3; };
  const auto evaluate = [&](const std::vector<bool>& pl) {
    Assignment a;
    a.on_pl = pl;
    double ps_sum = 0, ps_max = 0, pl_max = 0, latency = 0;
    std::string pl_max_name;
    for (std::size_t i = 0; i < n; ++i) {
      const ModuleTime& m = r.modules[i];
      if (pl[i]) {
        latency += *m.pl_ms;
        if (*m.pl_ms > pl_max) {
          pl_max = *m.pl_ms;
          pl_max_name = m.name;
        }
      } else {
        latency += m.ps_p95_ms;
        ps_sum += m.ps_mean_ms;
        ps_max = std::max(ps_max, m.ps_mean_ms);
      }
      // A PL module beside a PS one reads its input from memory, or writes its output there;
      // between two PL modules the data streams (no memory). The frame comes from, and the
      // results go to, the PS.
      if (pl[i] && (i == 0 || !pl[i - 1])) a.transfer_ms += transfer(m.in_bytes);
      if (pl[i] && (i + 1 == n || !pl[i + 1])) a.transfer_ms += transfer(m.out_bytes);
    }
    latency += a.transfer_ms;
    const double ps_bound = std::max(ps_sum / std::max(1, p.ps_cores), ps_max);
    a.frame_ms = std::max({ps_bound, pl_max, a.transfer_ms});
    a.bound = a.frame_ms == pl_max && pl_max > ps_bound ? "PL: " + pl_max_name : (a.frame_ms == a.transfer_ms && a.transfer_ms > ps_bound ? "AXI" : "PS");
    a.latency_ms = latency;
    a.meets = a.frame_ms <= p.frame_ms && a.latency_ms <= p.latency_ms;
    return a;
  };
  for (std::size_t mask = 0; mask < (std::size_t{1} << capable.size()); ++mask) {
    std::vector<bool> pl(n, false);
    for (std::size_t k = 0; k < capable.size(); ++k) pl[capable[k]] = (mask >> k) & 1u;
    r.assignments.push_back(evaluate(pl));
  }
  const auto pl_count = [](const Assignment& a) { return std::count(a.on_pl.begin(), a.on_pl.end(), true); };
  const auto excess = [&](const Assignment& a) { return std::max(a.frame_ms / p.frame_ms, a.latency_ms / p.latency_ms); };
  std::stable_sort(r.assignments.begin(), r.assignments.end(), [&](const Assignment& a, const Assignment& b) {
    if (a.meets != b.meets) return a.meets;
    if (a.meets) {
      if (pl_count(a) != pl_count(b)) return pl_count(a) < pl_count(b);
      return a.latency_ms < b.latency_ms;
    }
    return excess(a) < excess(b);
  });
  if (!r.assignments.empty() && r.assignments.front().meets) r.chosen = 0;
  for (std::size_t k = 0; k < r.assignments.size(); ++k) {
    bool same = true;
    for (std::size_t i = 0; i < n; ++i) same = same && r.assignments[k].on_pl[i] == r.modules[i].paper_pl;
    if (same) r.paper = k;
  }
  return r;
}

std::string partition_text(const PartitionResult& r) {
  const PartitionOptions& p = r.options;
  std::ostringstream os;
  os << "gaze partition: " << r.frames << " frames; targets: frame time <= " << fmt(p.frame_ms, 1) << " ms, latency <= " << fmt(p.latency_ms, 1)
     << " ms; PS " << (p.ps_a53 ? "times of the paper's ARM A53" : "times measured here") << ", " << p.ps_cores << " cores; AXI "
     << fmt(p.axi_gb_per_s, 2) << " GB/s + " << fmt(p.axi_setup_us, 0) << " us a transfer\n\n";
  os << std::left << std::setw(26) << "module" << std::right << std::setw(10) << "PS mean" << std::setw(10) << "PS p95" << std::setw(10) << "PL"
     << std::setw(11) << "paper i5" << std::setw(11) << "paper A53" << std::setw(11) << "paper hyb" << "  paper's side, where the PL time comes from\n";
  for (const ModuleTime& m : r.modules)
    os << std::left << std::setw(26) << m.name << std::right << std::setw(10) << fmt(m.ps_mean_ms) << std::setw(10) << fmt(m.ps_p95_ms) << std::setw(10)
       << (m.pl_ms ? fmt(*m.pl_ms) : std::string("-")) << std::setw(11) << fmt(m.paper_i5) << std::setw(11) << fmt(m.paper_a53) << std::setw(11)
       << fmt(m.paper_hybrid) << "  " << (m.paper_pl ? "PL" : "PS") << "; " << m.pl_source << "\n";
  os << "\n" << std::left << std::setw(8) << "rank" << std::right << std::setw(12) << "frame ms" << std::setw(12) << "latency ms" << std::setw(10) << "AXI ms"
     << "  meets  bound       assignment\n";
  for (std::size_t k = 0; k < r.assignments.size(); ++k) {
    const Assignment& a = r.assignments[k];
    const std::string tag = r.chosen && *r.chosen == k ? " (chosen)" : (k == r.paper ? " (paper's Tables 1-2)" : "");
    os << std::left << std::setw(8) << (k + 1) << std::right << std::setw(12) << fmt(a.frame_ms, 2) << std::setw(12) << fmt(a.latency_ms, 2) << std::setw(10)
       << fmt(a.transfer_ms, 3) << "  " << std::left << std::setw(5) << (a.meets ? "yes" : "no") << "  " << std::setw(10) << a.bound << "  "
       << a.label(r.modules) << tag << "\n";
  }
  os << "\n";
  if (r.chosen)
    os << "chosen: " << r.assignments[*r.chosen].label(r.modules) << ": " << fmt(1000.0 / r.assignments[*r.chosen].frame_ms, 1) << " fps, latency "
       << fmt(r.assignments[*r.chosen].latency_ms, 1) << " ms\n";
  else
    os << "no assignment meets both targets; the nearest is first (" << r.assignments.front().label(r.modules) << ")\n";
  const Assignment& pa = r.assignments[r.paper];
  os << "paper's Tables 1-2 (" << pa.label(r.modules) << "): " << fmt(pa.frame_ms, 2) << " ms a frame, latency " << fmt(pa.latency_ms, 1) << " ms in this model"
     << (pa.meets ? "" : " (misses a target)") << "\n";
  return os.str();
}

std::string partition_json(const PartitionResult& r) {
  nlohmann::json j;
  j["schema"] = "mcpl.gaze.partition/1";
  j["frames"] = r.frames;
  j["targets"] = {{"frame_ms", r.options.frame_ms}, {"latency_ms", r.options.latency_ms}};
  j["model"] = {{"ps_cores", r.options.ps_cores},       {"ps_times", r.options.ps_a53 ? "paper_a53" : "measured_here"},
                {"axi_gb_per_s", r.options.axi_gb_per_s}, {"axi_setup_us", r.options.axi_setup_us},
                {"pl_clock_mhz", r.options.pl_clock_mhz}, {"kde_cycles_p95", r.kde_cycles_p95}};
  for (const ModuleTime& m : r.modules) {
    nlohmann::json x = {{"name", m.name}, {"stage", m.stage}, {"ps_mean_ms", m.ps_mean_ms}, {"ps_p95_ms", m.ps_p95_ms}, {"ps_source", m.ps_source},
                        {"pl_source", m.pl_source}, {"in_bytes", m.in_bytes}, {"out_bytes", m.out_bytes}, {"paper_side", m.paper_pl ? "PL" : "PS"},
                        {"paper_ms", {{"i5", m.paper_i5}, {"a53", m.paper_a53}, {"hybrid", m.paper_hybrid}}}};
    x["pl_ms"] = m.pl_ms ? nlohmann::json(*m.pl_ms) : nlohmann::json(nullptr);
    j["modules"].push_back(x);
  }
  const auto assignment = [&](const Assignment& a) {
    nlohmann::json pl = nlohmann::json::array();
    for (std::size_t i = 0; i < r.modules.size(); ++i)
      if (a.on_pl[i]) pl.push_back(r.modules[i].name);
    return nlohmann::json{{"pl", pl}, {"frame_ms", a.frame_ms}, {"fps", 1000.0 / a.frame_ms}, {"latency_ms", a.latency_ms}, {"transfer_ms", a.transfer_ms},
                          {"bound", a.bound}, {"meets", a.meets}};
  };
  for (const Assignment& a : r.assignments) j["assignments"].push_back(assignment(a));
  j["chosen"] = r.chosen ? assignment(r.assignments[*r.chosen]) : nlohmann::json(nullptr);
  j["paper"] = assignment(r.assignments[r.paper]);
  return j.dump(1) + "\n";
}

void write_partition_picture(const PartitionResult& r, const fs::path& png) {
  const int width = 1100, left = 190, right = 30, lane = 34, gap = 10;
  std::vector<std::pair<std::string, const Assignment*>> rows;
  if (r.chosen) rows.emplace_back("chosen", &r.assignments[*r.chosen]);
  else rows.emplace_back("nearest", &r.assignments.front());
  rows.emplace_back("paper", &r.assignments[r.paper]);
  double span = r.options.latency_ms;
  for (const auto& row : rows) span = std::max(span, row.second->latency_ms);
  span *= 1.05;
  const int height = 70 + static_cast<int>(rows.size()) * (3 * lane + 2 * gap) + 56;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto x_of = [&](double ms) { return left + static_cast<int>((width - left - right) * ms / span); };
  const cv::Scalar ps(200, 140, 60), pl(60, 160, 60), axi(160, 160, 160), ink(30, 30, 30);
  cv::putText(img, "One frame's way through the modules (ms), frames pipelined: PS blue, PL green, AXI grey", {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1,
              cv::LINE_AA);
  int y = 50;
  for (const auto& [name, a] : rows) {
    const std::string title = name + ": " + a->label(r.modules);
    cv::putText(img, title.substr(0, 120), {10, y + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
    y += 22;
    const int y_ps = y, y_axi = y + lane, y_pl = y + 2 * lane;
    cv::putText(img, "PS", {left - 40, y_ps + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
    cv::putText(img, "AXI", {left - 40, y_axi + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
    cv::putText(img, "PL", {left - 40, y_pl + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
    double t = 0;
    const auto bar = [&](int lane_y, double from, double to, const cv::Scalar& c, const std::string& text) {
      const int x0 = x_of(from), x1 = std::max(x0 + 1, x_of(to));
      cv::rectangle(img, {x0, lane_y + 4}, {x1, lane_y + lane - 4}, c, cv::FILLED);
      cv::rectangle(img, {x0, lane_y + 4}, {x1, lane_y + lane - 4}, cv::Scalar(255, 255, 255), 1);
      if (x1 - x0 > 8 * static_cast<int>(text.size()) + 6)
        cv::putText(img, text, {x0 + 3, lane_y + lane / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    };
    const std::size_t n = r.modules.size();
    const double setup = r.options.axi_setup_us * 1e-3, rate = r.options.axi_gb_per_s * 1e9;
    for (std::size_t i = 0; i < n; ++i) {
      const bool on = a->on_pl[i];
      const ModuleTime& m = r.modules[i];
      if (on && (i == 0 || !a->on_pl[i - 1])) {
        const double d = setup + m.in_bytes / rate * 1e3;
        bar(y_axi, t, t + d, axi, "");
        t += d;
      }
      const double d = on ? *m.pl_ms : m.ps_p95_ms;
      std::string shortname = m.name.substr(0, m.name.find(' '));
      bar(on ? y_pl : y_ps, t, t + d, on ? pl : ps, shortname);
      t += d;
      if (on && (i + 1 == n || !a->on_pl[i + 1])) {
        const double e = setup + m.out_bytes / rate * 1e3;
        bar(y_axi, t, t + e, axi, "");
        t += e;
      }
    }
    y += 3 * lane + gap;
  }
  // The targets: the latency, and the frame time (a frame must leave every this often).
  const int top = 44, bottom = y;
  cv::line(img, {x_of(r.options.latency_ms), top}, {x_of(r.options.latency_ms), bottom}, cv::Scalar(40, 40, 220), 2);
  cv::putText(img, "latency target " + fmt(r.options.latency_ms, 0) + " ms", {x_of(r.options.latency_ms) - 150, bottom + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(40, 40, 220), 1, cv::LINE_AA);
  cv::line(img, {x_of(r.options.frame_ms), top}, {x_of(r.options.frame_ms), bottom}, cv::Scalar(0, 140, 255), 1);
  cv::putText(img, "frame " + fmt(r.options.frame_ms, 0) + " ms", {x_of(r.options.frame_ms) + 4, bottom + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 140, 255), 1, cv::LINE_AA);
  for (double ms = 0; ms <= span; ms += span > 400 ? 100 : (span > 150 ? 25 : 10)) {
    cv::line(img, {x_of(ms), bottom + 24}, {x_of(ms), bottom + 28}, ink, 1);
    cv::putText(img, fmt(ms, 0), {x_of(ms) - 8, bottom + 38}, cv::FONT_HERSHEY_SIMPLEX, 0.35, ink, 1, cv::LINE_AA);
  }
  io::write_image(png, img);
}

}  // namespace mcpl::gaze
