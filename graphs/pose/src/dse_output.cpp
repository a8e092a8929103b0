// What design-space exploration writes (mcpl/pose/dse.hpp): the table (CSV, JSON), the front as
// text, and runtime against power as pictures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "mcpl/io/atomic_file.hpp"
#include "mcpl/pose/dse.hpp"
#include "mcpl/viz/scatter.hpp"

namespace mcpl::pose {

namespace {

std::string status(const DsePoint& p) {
  if (!p.skipped.empty()) return "skipped";
  if (p.deadlocked) return "deadlock";
  return p.fits ? "fits" : "does not fit";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string num(double x, const char* fmt = "%.6g") {
  if (!std::isfinite(x)) return "";
  char b[40];
  std::snprintf(b, sizeof b, fmt, x);
  return b;
}

nlohmann::json maybe(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

std::string dse_csv(const DseResult& r) {
  std::ostringstream s;
  s << "algorithm,raster_cores,pairwise_cores,raster_memory,particles,architecture,status,ms_per_iteration,watts,mj_per_iteration,dsp,bram18,lut,ff,"
       "overflow,bottleneck,error_cm,trans_cm,rot_deg,success,cpu_fixed_ms_per_iteration,pareto,paper,why\n";
  for (const DsePoint& p : r.points) {
    const DseConfig& c = p.config;
    const bool ran = p.skipped.empty();
    s << to_string(c.algorithm) << "," << c.raster_cores << "," << c.pairwise_cores << "," << c.raster_memory << "," << c.particles << ","
      << to_string(c.architecture) << "," << status(p) << ",";
    if (ran) {
      s << num(p.ms_per_iteration) << "," << num(p.watts) << "," << num(p.mj_per_iteration) << "," << num(p.resources.dsp, "%.0f") << ","
        << num(p.resources.bram18, "%.0f") << "," << num(p.resources.lut, "%.0f") << "," << num(p.resources.ff, "%.0f") << "," << csv_field(p.overflow) << ","
        << csv_field(p.bottleneck) << "," << num(p.accuracy.error_cm) << "," << num(p.accuracy.trans_cm) << "," << num(p.accuracy.rot_deg) << ","
        << (p.accuracy.has_truth ? (p.accuracy.success ? "yes" : "no") : "") << "," << num(p.accuracy.cpu_ms_per_iteration) << ",";
    } else {
      s << ",,,,,,,,,,,,,,";
    }
    s << (p.pareto ? "yes" : "no") << "," << p.paper << "," << csv_field(!p.skipped.empty() ? p.skipped : p.deadlocked ? p.deadlock : p.overflow) << "\n";
  }
  return s.str();
}

nlohmann::json dse_json(const DseResult& r) {
  nlohmann::json j;
  j["object"] = r.object;
  j["frame"] = r.frame;
  j["seconds"] = r.seconds;
  j["cpu_runs"] = r.cpu_runs;
  j["iterations"] = r.space.iterations;
  j["seed"] = r.space.seed;
  j["fixed_window"] = r.fixed_window;
  nlohmann::json pts = nlohmann::json::array();
  for (const DsePoint& p : r.points) {
    const DseConfig& c = p.config;
    nlohmann::json o = {{"name", c.name()},
                        {"algorithm", to_string(c.algorithm)},
                        {"raster_cores", c.raster_cores},
                        {"pairwise_cores", c.pairwise_cores},
                        {"raster_memory", c.raster_memory},
                        {"particles", c.particles},
                        {"architecture", to_string(c.architecture)},
                        {"status", status(p)},
                        {"pareto", p.pareto},
                        {"paper", p.paper}};
    if (!p.skipped.empty()) {
      o["why"] = p.skipped;
    } else {
      o["ms_per_iteration"] = p.ms_per_iteration;
      o["watts"] = p.watts;
      o["mj_per_iteration"] = p.mj_per_iteration;
      o["resources"] = {{"dsp", p.resources.dsp}, {"bram18", p.resources.bram18}, {"lut", p.resources.lut}, {"ff", p.resources.ff}};
      o["fits"] = p.fits;
      if (!p.fits) o["overflow"] = p.overflow;
      if (p.deadlocked) o["deadlock"] = p.deadlock;
      o["bottleneck"] = p.bottleneck;
      o["accuracy"] = {{"has_truth", p.accuracy.has_truth},
                       {"success", p.accuracy.success},
                       {"error_cm", maybe(p.accuracy.error_cm)},
                       {"trans_cm", maybe(p.accuracy.trans_cm)},
                       {"rot_deg", maybe(p.accuracy.rot_deg)},
                       {"cpu_fixed_ms_per_iteration", p.accuracy.cpu_ms_per_iteration}};
    }
    pts.push_back(o);
  }
  j["points"] = pts;
  return j;
}

std::string pareto_text(const DseResult& r) {
  std::vector<const DsePoint*> f;
  for (const DsePoint& p : r.points)
    if (p.pareto) f.push_back(&p);
  std::stable_sort(f.begin(), f.end(), [](auto* a, auto* b) { return a->ms_per_iteration < b->ms_per_iteration; });
  std::ostringstream s;
  s << "Pareto front (time, energy, error): " << f.size() << " of " << r.points.size() << " configurations\n";
  char line[320];
  std::snprintf(line, sizeof line, "  %-32s %10s %8s %10s %10s %7s %7s  %s\n", "configuration", "ms/iter", "W", "mJ/iter", "error cm", "DSP %", "BRAM %",
                "bottleneck");
  s << line;
  const hw::Device d = hw::xczu9eg();
  for (const DsePoint* p : f) {
    std::snprintf(line, sizeof line, "  %-32s %10.3f %8.2f %10.3f %10s %7.0f %7.0f  %s%s\n", p->config.name().c_str(), p->ms_per_iteration, p->watts,
                  p->mj_per_iteration, p->accuracy.has_truth ? num(p->accuracy.error_cm, "%.2f").c_str() : "-", 100 * p->resources.dsp / d.capacity.dsp,
                  100 * p->resources.bram18 / d.capacity.bram18, p->bottleneck.c_str(), p->paper.empty() ? "" : ("  [" + p->paper + "]").c_str());
    s << line;
  }
  return s.str();
}

void write_dse_plots(const DseResult& r, const std::filesystem::path& svg, const std::filesystem::path& png) {
  viz::ScatterPlot plot;
  plot.title = "Design space of '" + r.object + "' on the XCZU9EG at 200 MHz (predicted; accuracy on " + r.frame + ")";
  plot.x_label = "runtime per iteration (ms)";
  plot.y_label = "power (W)";
  plot.marked_name = "Pareto front (t, E, err)";
  plot.join_marked = false;
  std::vector<std::string> keys;
  const auto group = [&](const std::string& k) {
    const auto it = std::find(keys.begin(), keys.end(), k);
    if (it != keys.end()) return static_cast<std::size_t>(it - keys.begin());
    keys.push_back(k);
    return keys.size() - 1;
  };
  bool several_archs = r.space.architectures.size() > 1;
  for (const DsePoint& p : r.points) {
    if (!p.skipped.empty() || p.deadlocked) continue;
    std::string k = to_string(p.config.algorithm);
    if (several_archs) k += " (" + to_string(p.config.architecture) + ")";
    if (!p.fits) k = "does not fit";
    viz::ScatterPoint q;
    q.x = p.ms_per_iteration;
    q.y = p.watts;
    q.group = group(k);
    q.marked = p.pareto;
    if (!p.paper.empty()) q.label = p.paper + ": " + to_string(p.config.algorithm) + " rc" + std::to_string(p.config.raster_cores);
    plot.points.push_back(q);
  }
  plot.groups = keys;
  // Runtimes span decades (one raster core to sixteen, 64 particles to 256): a log axis keeps the
  // fast designs, where the front lies, from being squeezed against the axis.
  double lo = 0, hi = 0;
  for (const viz::ScatterPoint& q : plot.points) {
    lo = lo == 0 ? q.x : std::min(lo, q.x);
    hi = std::max(hi, q.x);
  }
  plot.log_x = lo > 0 && hi / lo > 20;
  if (plot.log_x) plot.x_label += ", log scale";
  io::write_file(svg, viz::scatter_svg(plot));
  viz::write_scatter_png(plot, png.string());
}

}  // namespace mcpl::pose
