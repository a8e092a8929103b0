// Design-space exploration (mcpl/pose/dse.hpp): the sweep, the CPU runs it cannot avoid (one
// fixed-point run and one recorded run per algorithm, particles and window) and the replays it
// makes instead of the rest.
#include "mcpl/pose/dse.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "mcpl/hw/power.hpp"
#include "mcpl/pose/numeric.hpp"
#include "mcpl/runtime/interrupt.hpp"
#include "mcpl/pose/report.hpp"

namespace mcpl::pose {

namespace fs = std::filesystem;

namespace {

void check_list(const std::vector<int>& v, const char* option, int least, const char* why) {
  if (v.empty()) throw std::invalid_argument(std::string(option) + ": the list is empty");
  for (int x : v)
    if (x < least) throw std::invalid_argument(std::string(option) + ": " + std::to_string(x) + " is not allowed (" + why + ")");
}

// The first paper's configurations (Table 3: each tool's own, Table 4: the filters with 16 raster
// cores), by object name, in pixels of the sweep's pixel step (the paper's are the camera's); for
// another object its own window stands in for Table 3's.
int table3_window(const std::string& object, int own, int pixel_step) {
  static const std::map<std::string, int> w{{"clamp", 150}, {"grey_pliers", 80}, {"red_pliers", 80}, {"longnose_pliers", 80}, {"screwdriver", 70}, {"flashlight", 80}};
  const auto it = w.find(object);
  return it == w.end() ? own : (it->second + pixel_step - 1) / pixel_step;
}

int nearest(const std::vector<int>& v, int x) {
  int best = v.front();
  for (int y : v)
    if (std::abs(y - x) < std::abs(best - x)) best = y;
  return best;
}

ConfigureOptions options_of(const DseConfig& c, const DseSpace& s) {
  ConfigureOptions o;
  o.algorithm = c.algorithm;
  o.raster_cores = c.raster_cores;
  o.pairwise_cores = c.pairwise_cores;
  o.raster_memory = c.raster_memory;
  o.pixel_step = s.pixel_step;
  o.particles = c.particles;
  o.iterations = s.iterations;
  o.seed = s.seed;
  return o;
}

DseAccuracy accuracy_of(const Problem& p, const EstimateResult& r, const std::vector<metrics::PartModelInfo>& info) {
  const Report rep = make_report(p, r, info);
  DseAccuracy a;
  a.has_truth = rep.has_truth;
  a.success = rep.success;
  a.cpu_ms_per_iteration = rep.per_iteration_ms;
  if (rep.has_truth) {
    a.error_cm = a.trans_cm = a.rot_deg = 0;
    for (const PartResult& pr : rep.parts) {
      a.error_cm = std::max(a.error_cm, pr.errors.add_s_cm);
      a.trans_cm = std::max(a.trans_cm, pr.errors.trans_err_cm);
      a.rot_deg = std::max(a.rot_deg, pr.errors.rot_err_sym_deg);
    }
  }
  return a;
}

}  // namespace

std::string DseConfig::name() const {
  std::ostringstream s;
  s << to_string(algorithm) << " rc" << raster_cores << " pc" << pairwise_cores << " w" << raster_memory << " m" << particles << " " << to_string(architecture);
  return s.str();
}

void check_space(const DseSpace& s, const scene::Frame& frame) {
  if (s.algorithms.empty()) throw std::invalid_argument("--algorithms: the list is empty");
  if (s.architectures.empty()) throw std::invalid_argument("--architectures: the list is empty");
  check_list(s.raster_cores, "--raster-cores", 1, "a unary unit needs at least 1 raster core");
  check_list(s.pairwise_cores, "--pairwise-cores", 0, "a core count cannot be negative");
  check_list(s.particles, "--particles", 1, "a filter needs at least 1 particle");
  check_list(s.raster_memory, "--raster-mem", 8, "the raster core's window is at least 8 x 8 pixels");
  if (s.pixel_step < 1 || s.pixel_step > kMaxPixelStep)
    throw std::invalid_argument("--pixel-step: " + std::to_string(s.pixel_step) + " is not allowed (1 to " + std::to_string(kMaxPixelStep) + ")");
  const int width = (frame.camera.width + s.pixel_step - 1) / s.pixel_step, height = (frame.camera.height + s.pixel_step - 1) / s.pixel_step;
  const int side = std::min(width, height);
  for (int w : s.raster_memory)
    if (w > side)
      throw std::invalid_argument("--raster-mem: " + std::to_string(w) + " x " + std::to_string(w) + " is larger than the image of '" + frame.id + "' (" +
                                  std::to_string(width) + " x " + std::to_string(height) + (s.pixel_step > 1 ? " at pixel step " + std::to_string(s.pixel_step) : std::string()) +
                                  "): the window must fit in it");
  if (s.iterations < 1) throw std::invalid_argument("--iterations: " + std::to_string(s.iterations) + " is not allowed (at least 1)");
}

DseResult explore(const fs::path& urdf, const scene::Frame& frame, const DseSpace& space, const model::LoadOptions& load, const DseProgress& progress,
                  const CycleModel& m, const hw::Device& device) {
  check_space(space, frame);
  const auto t0 = std::chrono::steady_clock::now();
  const model::ArticulatedModel model = model::load_urdf(urdf, load);
  DseResult res;
  res.object = model.name();
  res.frame = frame.id;
  res.space = space;
  // configure()'s own choices for the object: whether NBP needs a pairwise core, its window.
  ConfigureOptions own;
  own.algorithm = Algorithm::nbp;
  own.pixel_step = space.pixel_step;
  const Design defaults = configure(model, urdf, own);
  const bool needs_pairwise = defaults.synth.pairwise_cores > 0;
  res.fixed_window = defaults.synth.raster_memory;
  const std::vector<metrics::PartModelInfo> info = metrics::make_model_info(model);
  const int paper_window = nearest(space.raster_memory, table3_window(model.name(), res.fixed_window, space.pixel_step));
  const int paper_particles = *std::max_element(space.particles.begin(), space.particles.end());

  // The sweep, grouped by what a CPU run depends on.
  struct Group {
    Algorithm algorithm;
    int particles, window;
    std::vector<DseConfig> configs;
  };
  std::vector<Group> groups;
  std::size_t total = 0;
  for (Algorithm a : space.algorithms)
    for (int mp : space.particles)
      for (int w : space.raster_memory) {
        Group g{a, mp, w, {}};
        // Pairwise cores exist only where NBP has Datastream2; elsewhere one design stands for every count.
        std::vector<int> pcs = space.pairwise_cores;
        if (a != Algorithm::nbp || !needs_pairwise) pcs = {0};
        for (int rc : space.raster_cores)
          for (int pc : pcs)
            for (Architecture arch : space.architectures) g.configs.push_back({a, rc, pc, w, mp, arch});
        total += g.configs.size();
        groups.push_back(std::move(g));
      }

  // Time left: a group's CPU runs cost about its particles to a power (NBP's pairwise work grows
  // faster than linearly), at the rate the runs so far of its algorithm (or any) took.
  const auto work = [](const Group& g) { return std::pow(static_cast<double>(g.particles), g.algorithm == Algorithm::nbp ? 1.3 : 1.0); };
  std::map<Algorithm, std::pair<double, double>> timed;  // algorithm -> (seconds, work) of its finished groups
  std::size_t group_at = 0;
  const auto seconds_left = [&]() {
    double all_s = 0, all_w = 0;
    for (const auto& t : timed) {
      all_s += t.second.first;
      all_w += t.second.second;
    }
    if (all_w <= 0) return -1.0;
    double left = 0;
    for (std::size_t i = group_at; i < groups.size(); ++i) {
      const auto it = timed.find(groups[i].algorithm);
      left += work(groups[i]) * (it != timed.end() ? it->second.first / it->second.second : all_s / all_w);
    }
    return left;
  };
  std::size_t done = 0;
  const hw::PowerModel pm;
  for (const Group& g : groups) {
    const auto tell = [&](const std::string& what) {
      if (progress) progress(done, total, seconds_left(), what);
      throw_if_stopped();  // Ctrl-C: between the sweep's groups
    };
    const auto g0 = std::chrono::steady_clock::now();
    group_at = static_cast<std::size_t>(&g - groups.data());
    // Skipped configurations need no run.
    std::vector<const DseConfig*> runnable;
    for (const DseConfig& c : g.configs) {
      if (c.algorithm == Algorithm::nbp && needs_pairwise && c.pairwise_cores < 1) {
        DsePoint pt;
        pt.config = c;
        pt.skipped = "'" + model.name() + "' has a part with two neighbours: NBP needs at least 1 pairwise core";
        res.points.push_back(std::move(pt));
        ++done;
      } else {
        runnable.push_back(&c);
      }
    }
    if (runnable.empty()) continue;
    // The group's two CPU runs, at one raster core and one pairwise core: the cores change only
    // where the work goes, which with_design_cores redoes on the record.
    DseConfig base = *runnable.front();
    base.raster_cores = 1;
    base.pairwise_cores = base.algorithm == Algorithm::nbp && needs_pairwise ? 1 : 0;
    Problem p = make_problem(configure(model, urdf, options_of(base, space)), urdf.parent_path(), frame, load);
    const std::string what = to_string(g.algorithm) + ", " + std::to_string(g.particles) + " particles, window " + std::to_string(g.window);
    tell("running " + what + " in fixed point");
    const DseAccuracy acc = accuracy_of(p, estimate_numeric(p, Numeric::fixed, space.threads), info);
    tell("recording " + what + " for the hardware model");
    const ServiceRecord priced = price_record(p, record_for_hardware(p), m);
    res.cpu_runs += 2;
    auto& t = timed[g.algorithm];
    t.first += std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    t.second += work(g);
    group_at = static_cast<std::size_t>(&g - groups.data()) + 1;
    for (const DseConfig* c : runnable) {
      DsePoint pt;
      pt.config = *c;
      pt.accuracy = acc;
      p.design.synth.raster_cores = c->raster_cores;
      p.design.synth.pairwise_cores = c->pairwise_cores;
      const HardwareTiming h = predict_priced(p, with_design_cores(p, priced), m, device, c->architecture);
      pt.deadlocked = h.timing.deadlocked;
      pt.deadlock = h.timing.deadlock;
      pt.ms_per_iteration = h.timing.ms_per_iteration;
      const auto stages = h.critical_stages();
      if (!stages.empty()) pt.bottleneck = stages.front().first;
      const DesignResources r = predict_resources(p, device, c->architecture);
      pt.resources = r.total;
      pt.fits = r.overflows.empty();
      for (const hw::Overflow& o : r.overflows) pt.overflow += (pt.overflow.empty() ? "" : "; ") + o.message();
      pt.watts = pm.watts(r.total, device.clock_mhz);
      pt.mj_per_iteration = pt.watts * pt.ms_per_iteration;
      if (c->architecture == Architecture::shared && c->particles == paper_particles && c->raster_memory == paper_window) {
        if (c->algorithm == Algorithm::nbp && c->raster_cores == 8 && c->pairwise_cores == (needs_pairwise ? 1 : 0)) pt.paper = "Table 3";
        if (c->algorithm != Algorithm::nbp && c->raster_cores == 16) pt.paper = "Table 4";
      }
      res.points.push_back(std::move(pt));
      ++done;
      tell("replayed " + c->name());
    }
  }
  // Sweep order, whatever order the groups ran in.
  std::vector<DsePoint> ordered;
  for (const Group& g : groups)
    for (const DseConfig& c : g.configs)
      for (DsePoint& pt : res.points)
        if (pt.config.name() == c.name()) ordered.push_back(std::move(pt));
  res.points = std::move(ordered);
  mark_pareto(res.points);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress(total, total, 0, "done");
  return res;
}

void mark_pareto(std::vector<DsePoint>& pts) {
  bool truth = false;
  for (const DsePoint& p : pts)
    if (p.usable() && p.accuracy.has_truth) truth = true;
  const auto objectives = [&](const DsePoint& p) {
    return std::array<double, 3>{p.ms_per_iteration, p.mj_per_iteration, truth ? p.accuracy.error_cm : 0.0};
  };
  for (DsePoint& p : pts) {
    p.pareto = false;
    if (!p.usable()) continue;
    const auto a = objectives(p);
    bool dominated = false;
    for (const DsePoint& q : pts) {
      if (&q == &p || !q.usable()) continue;
      const auto b = objectives(q);
      bool no_worse = true, better = false;
      for (int k = 0; k < 3; ++k) {
        no_worse = no_worse && b[k] <= a[k];
        better = better || b[k] < a[k];
      }
      if (no_worse && better) {
        dominated = true;
        break;
      }
    }
    p.pareto = !dominated;
  }
}

Design design_of(const DseResult& r, const fs::path& urdf, const DseConfig& c, const model::LoadOptions& load) {
  return configure(model::load_urdf(urdf, load), urdf, options_of(c, r.space));
}

}  // namespace mcpl::pose
