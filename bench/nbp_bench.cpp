// nbp_bench: how fast PMPNBP runs, per tool, on the first frame of data/scenes with the design
// `mcpl configure` makes (256 particles per directed edge unless --particles):
// Each time is an iteration's in steady state (pose::steady_ms): the mean of the iterations but
// the first and the last. Not the median iteration: the graph overlaps consecutive iterations (a
// node's next one starts when its own messages are in), so its iterations end at uneven
// intervals, and the median of uneven intervals can read well below their mean.
//   ms_per_iter_1t         the streamed graph on the TBB executor, 1 thread,
//                          its per-particle streams in bursts (GraphOptions::burst: auto_burst)
//   ms_per_iter_2t         ... 2 threads
//   fused_ms_per_iter_1t   the fused-loop baseline (same kernels, no runtime), 1 thread
//   fused_ms_per_iter_2t   ... 2 threads
//   overhead_pct           the runtime's cost against the fused loop, 2 threads: 100 (graph / fused - 1)
//   overhead_pct_1t        ... 1 thread
//   burst1_ms_per_iter_2t  the graph with a particle a token (the FPGA's stream), 2 threads,
//   burst1_overhead_pct    and its cost against the fused loop
//   renders_per_s          raster-core evaluations per second in the 2-thread graph
// and over the tools median_ms_per_iter_2t and max_ms_per_iter_2t (the slowest tool),
// then, for the clamp, time per iteration against particles (64 .. 1024), against the mesh
// tolerance (0 = the meshes as they are .. 2 px) and against the window (half to 1.5 times its
// own), and the resident memory after each iteration of a long run
// (it must not grow with iterations). Graph and fused runs alternate and each figure is the best
// of --repeat runs, so a busy machine shifts both alike: compare ratios within one run.
//
//   ./bench/nbp_bench [--json] [--quick] [--iterations N] [--repeat K] [--particles M] [--mesh-tolerance-px X] [--pixel-step N] [--objects a,b]
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace fs = std::filesystem;
using namespace mcpl;

namespace {

const fs::path kSource = MCPL_SOURCE_DIR;

struct Args {
  bool json = false, quick = false;
  int iterations = 10, repeat = 2, particles = 256;
  double mesh_tolerance_px = pose::ConfigureOptions{}.mesh_tolerance_px;
  int pixel_step = pose::ConfigureOptions{}.pixel_step;
  std::vector<std::string> objects{"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"};
};

double rss_mb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

pose::Problem problem_for(const std::string& tool, int particles, int iterations, double mesh_tolerance_px, int pixel_step, int window = 0) {
  const fs::path urdf = kSource / "data/objects" / tool / (tool + ".urdf");
  const auto m = model::load_urdf(urdf);
  pose::ConfigureOptions o;
  o.particles = particles;
  o.iterations = iterations;
  o.mesh_tolerance_px = mesh_tolerance_px;
  o.pixel_step = pixel_step;
  o.raster_memory = window;
  pose::Design d = pose::configure(m, urdf, o);
  return pose::make_problem(d, urdf.parent_path(), scene::read_toolparts(kSource / "data/scenes/annotations" / (tool + "_0000000000_poses.yaml")));
}

double graph_ms(const pose::Problem& p, int threads, std::uint64_t* renders = nullptr, std::size_t burst = 0, bool priorities = true) {
  pose::GraphOptions o;
  o.run.executor = ExecutorKind::tbb;
  o.run.threads = threads;
  o.run.priorities = priorities;
  o.burst = burst;
  const pose::EstimateResult r = pose::estimate_graph(p, o);
  if (renders) *renders = r.renders / static_cast<std::uint64_t>(p.iterations());
  return pose::steady_ms(r.iteration_ms);
}

double fused_ms(const pose::Problem& p, int threads) { return pose::steady_ms(pose::estimate_fused(p, threads).iteration_ms); }

template <class F>
double best_of(int k, F f) {
  double best = 1e300;
  for (int i = 0; i < k; ++i) best = std::min(best, f());
  return best;
}

std::size_t triangles_of(const pose::Problem& p) {
  std::size_t n = 0;
  for (const auto& node : p.nodes) n += node.unary->triangles.size();  // as the raster cores draw them
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "nbp_bench: " << s << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (s == "--json") a.json = true;
    else if (s == "--quick") a.quick = true;
    else if (s == "--iterations") a.iterations = std::stoi(next());
    else if (s == "--repeat") a.repeat = std::stoi(next());
    else if (s == "--particles") a.particles = std::stoi(next());
    else if (s == "--mesh-tolerance-px") a.mesh_tolerance_px = std::stod(next());
    else if (s == "--pixel-step") a.pixel_step = std::stoi(next());
    else if (s == "--objects") {
      a.objects.clear();
      std::stringstream ss(next());
      for (std::string o; std::getline(ss, o, ',');) a.objects.push_back(o);
    } else {
      std::cerr << "nbp_bench: unknown option '" << s << "'\n(options: --json --quick --iterations N --repeat K --particles M --mesh-tolerance-px X --pixel-step N --objects a,b)\n";
      return 2;
    }
  }
  if (a.quick) {
    a.iterations = 2;
    a.repeat = 1;
    a.particles = std::min(a.particles, 32);
  }
  nlohmann::json j;
  j["particles"] = a.particles;
  j["iterations"] = a.iterations;
  j["repeat"] = a.repeat;
  j["mesh_tolerance_px"] = a.mesh_tolerance_px;
  j["pixel_step"] = a.pixel_step;
  nlohmann::json objects = nlohmann::json::array();
  std::vector<double> two, overheads;
  if (!a.json) std::cerr << "nbp_bench: " << a.particles << " particles per directed edge, " << a.iterations << " iterations per run, best of " << a.repeat << "\n";
  for (const std::string& tool : a.objects) {
    const pose::Problem p = problem_for(tool, a.particles, a.iterations, a.mesh_tolerance_px, a.pixel_step);
    std::uint64_t renders = 0;
    double g1 = 1e300, g2 = 1e300, f1 = 1e300, f2 = 1e300, b2 = 1e300;
    for (int k = 0; k < a.repeat; ++k) {  // interleaved: a busy moment costs every variant alike
      g2 = std::min(g2, graph_ms(p, 2, &renders));
      f2 = std::min(f2, fused_ms(p, 2));
      b2 = std::min(b2, graph_ms(p, 2, nullptr, 1));
      g1 = std::min(g1, graph_ms(p, 1));
      f1 = std::min(f1, fused_ms(p, 1));
    }
    const double rps = static_cast<double>(renders) / (g2 / 1000.0);
    objects.push_back({{"name", tool},
                       {"parts", p.nodes.size()},
                       {"streams", p.streams.size()},
                       {"triangles", triangles_of(p)},
                       {"burst", pose::auto_burst(p)},
                       {"ms_per_iter_1t", g1},
                       {"ms_per_iter_2t", g2},
                       {"fused_ms_per_iter_1t", f1},
                       {"fused_ms_per_iter_2t", f2},
                       {"overhead_pct", 100.0 * (g2 / f2 - 1.0)},
                       {"overhead_pct_1t", 100.0 * (g1 / f1 - 1.0)},
                       {"burst1_ms_per_iter_2t", b2},
                       {"burst1_overhead_pct", 100.0 * (b2 / f2 - 1.0)},
                       {"speedup_2t", g1 / g2},
                       {"renders_per_iter", renders},
                       {"renders_per_s", rps}});
    two.push_back(g2);
    overheads.push_back(100.0 * (g2 / f2 - 1.0));
    if (!a.json)
      std::cerr << std::fixed << std::setprecision(1) << "  " << std::setw(16) << std::left << tool << std::right << " 1t " << std::setw(7) << g1
                << " ms   2t " << std::setw(7) << g2 << " ms   fused 1t " << std::setw(7) << f1 << " ms   2t " << std::setw(7) << f2
                << " ms   overhead 1t " << std::setw(5) << 100.0 * (g1 / f1 - 1.0) << " %   2t " << std::setw(5) << 100.0 * (g2 / f2 - 1.0)
                << " %   burst 1: " << std::setw(7) << b2 << " ms (" << 100.0 * (b2 / f2 - 1.0) << " %)   " << std::setprecision(0) << rps
                << " renders/s\n";
  }
  j["objects"] = objects;
  j["median_ms_per_iter_2t"] = pose::median(two);
  j["max_ms_per_iter_2t"] = two.empty() ? 0.0 : *std::max_element(two.begin(), two.end());  // the goal: no tool above 25 ms
  j["median_overhead_pct"] = pose::median(overheads);  // the goal: within 5 %

  const std::string scaling_tool = std::find(a.objects.begin(), a.objects.end(), "clamp") != a.objects.end() ? "clamp" : a.objects.front();
  // What the runtime's two measures do, on the clamp and the grey pliers: particles a token (1,
  // the FPGA's stream, or the CPU's burst) and the pairwise cores' priorities, on and off,
  // against the fused loop; interleaved, best of --repeat (at least 3).
  nlohmann::json scheduling = nlohmann::json::array();
  for (const std::string& tool : a.objects) {
    if (tool != "clamp" && tool != "grey_pliers") continue;
    const pose::Problem p = problem_for(tool, a.particles, a.iterations, a.mesh_tolerance_px, a.pixel_step);
    double best[5] = {1e300, 1e300, 1e300, 1e300, 1e300};
    for (int k = 0; k < std::max(a.repeat, a.quick ? 1 : 3); ++k) {
      best[0] = std::min(best[0], fused_ms(p, 2));
      best[1] = std::min(best[1], graph_ms(p, 2, nullptr, 1, false));
      best[2] = std::min(best[2], graph_ms(p, 2, nullptr, 1, true));
      best[3] = std::min(best[3], graph_ms(p, 2, nullptr, 0, false));
      best[4] = std::min(best[4], graph_ms(p, 2, nullptr, 0, true));
    }
    const auto pct = [&](double g) { return 100.0 * (g / best[0] - 1.0); };
    scheduling.push_back({{"object", tool},
                          {"fused_ms_per_iter_2t", best[0]},
                          {"burst1_no_priorities", {{"ms_per_iter_2t", best[1]}, {"overhead_pct", pct(best[1])}}},
                          {"burst1_priorities", {{"ms_per_iter_2t", best[2]}, {"overhead_pct", pct(best[2])}}},
                          {"burst_no_priorities", {{"ms_per_iter_2t", best[3]}, {"overhead_pct", pct(best[3])}}},
                          {"burst_priorities", {{"ms_per_iter_2t", best[4]}, {"overhead_pct", pct(best[4])}}}});
    if (!a.json)
      std::cerr << "  " << tool << " overhead, 2 threads: burst 1 " << std::setprecision(1) << pct(best[1]) << " % (priorities " << pct(best[2])
                << " %), burst " << pose::auto_burst(p) << " " << pct(best[3]) << " % (priorities " << pct(best[4]) << " %)\n";
  }
  j["scheduling"] = scheduling;
  nlohmann::json by_particles = nlohmann::json::array();
  for (int m : a.quick ? std::vector<int>{16, 32} : std::vector<int>{64, 128, 256, 512, 1024}) {
    const pose::Problem p = problem_for(scaling_tool, m, a.iterations, a.mesh_tolerance_px, a.pixel_step);
    const double ms = best_of(a.repeat, [&] { return graph_ms(p, 2); });
    by_particles.push_back({{"particles", m}, {"ms_per_iter_2t", ms}});
    if (!a.json) std::cerr << "  " << scaling_tool << " " << std::setw(5) << m << " particles: " << std::setprecision(1) << ms << " ms per iteration (2t)\n";
  }
  j["particles_scaling"] = {{"object", scaling_tool}, {"runs", by_particles}};
  nlohmann::json by_tolerance = nlohmann::json::array();
  for (double px : a.quick ? std::vector<double>{1} : std::vector<double>{0, 0.25, 0.5, 1, 2}) {
    const pose::Problem p = problem_for(scaling_tool, a.particles, a.iterations, px, a.pixel_step);
    const double ms = best_of(a.repeat, [&] { return graph_ms(p, 2); });
    by_tolerance.push_back({{"mesh_tolerance_px", px}, {"triangles", triangles_of(p)}, {"ms_per_iter_2t", ms}});
    if (!a.json)
      std::cerr << "  " << scaling_tool << " mesh tolerance " << px << " px (" << triangles_of(p) << " triangles): " << std::setprecision(1) << ms
                << " ms per iteration (2t)\n";
  }
  j["mesh_tolerance_scaling"] = {{"object", scaling_tool}, {"runs", by_tolerance}};
  nlohmann::json by_step = nlohmann::json::array();
  for (int step : a.quick ? std::vector<int>{2} : std::vector<int>{1, 2, 3}) {
    const pose::Problem p = problem_for(scaling_tool, a.particles, a.iterations, a.mesh_tolerance_px, step);
    const double ms = best_of(a.repeat, [&] { return graph_ms(p, 2); });
    by_step.push_back({{"pixel_step", step}, {"window", p.design.synth.raster_memory}, {"ms_per_iter_2t", ms}});
    if (!a.json) std::cerr << "  " << scaling_tool << " pixel step " << step << ": " << std::setprecision(1) << ms << " ms per iteration (2t)\n";
  }
  j["pixel_step_scaling"] = {{"object", scaling_tool}, {"runs", by_step}};
  nlohmann::json by_window = nlohmann::json::array();
  const int own = problem_for(scaling_tool, a.particles, a.iterations, a.mesh_tolerance_px, a.pixel_step).design.synth.raster_memory;
  for (double f : a.quick ? std::vector<double>{1} : std::vector<double>{0.5, 0.75, 1, 1.5}) {
    const int w = std::max(16, static_cast<int>(f * own));
    const pose::Problem p = problem_for(scaling_tool, a.particles, a.iterations, a.mesh_tolerance_px, a.pixel_step, w);
    const double ms = best_of(a.repeat, [&] { return graph_ms(p, 2); });
    by_window.push_back({{"window", w}, {"ms_per_iter_2t", ms}});
    if (!a.json) std::cerr << "  " << scaling_tool << " window " << w << " px: " << std::setprecision(1) << ms << " ms per iteration (2t)\n";
  }
  j["window_scaling"] = {{"object", scaling_tool}, {"own_window", own}, {"runs", by_window}};

  // Memory over a long run: the resident set after each iteration.
  {
    const int n = a.quick ? 6 : 60;
    const pose::Problem p = problem_for(scaling_tool, a.particles, n, a.mesh_tolerance_px, a.pixel_step);
    std::vector<double> rss;
    pose::GraphOptions o;
    o.run.executor = ExecutorKind::tbb;
    o.run.threads = 2;
    o.burst = 0;
    (void)pose::estimate_graph(p, o, [&](int, double, const std::vector<pose::Particle>&) { rss.push_back(rss_mb()); });
    const std::size_t early = std::min<std::size_t>(rss.size() - 1, 4);
    j["memory"] = {{"object", scaling_tool},
                   {"iterations", n},
                   {"rss_mb_after_iteration_5", rss[early]},
                   {"rss_mb_after_last_iteration", rss.back()},
                   {"growth_mb", rss.back() - rss[early]}};
    if (!a.json)
      std::cerr << "  memory: " << std::setprecision(1) << rss[early] << " MB after iteration " << early + 1 << ", " << rss.back() << " MB after iteration " << n
                << "\n";
  }
  if (a.json) std::cout << j.dump(2) << "\n";
  else std::cout << "median over the tools, 2 threads: " << std::setprecision(1) << pose::median(two) << " ms per iteration\n";
  return 0;
}
