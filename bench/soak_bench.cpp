// soak_bench: NBP on the clamp for many iterations (1000 unless --iterations), the streamed graph
// on the TBB executor with 2 threads, as `mcpl run` runs it: the resident memory after every
// iteration must stay flat once the first few have sized the buffers, and the time per
// iteration must not drift. Prints one JSON object (--json) or a summary; progress on stderr
// every 100 iterations. A bench, not a test: it takes a quarter of a minute and its figures are
// the machine's.
//
//   ./bench/soak_bench [--json] [--iterations N] [--object clamp] [--particles M]
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace fs = std::filesystem;
using namespace mcpl;

namespace {

double rss_mb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += v[i];
  return to > from ? s / static_cast<double>(to - from) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int iterations = 1000, particles = 256;
  std::string object = "clamp";
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "soak_bench: " << s << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (s == "--json") json = true;
    else if (s == "--iterations") iterations = std::stoi(next());
    else if (s == "--particles") particles = std::stoi(next());
    else if (s == "--object") object = next();
    else {
      std::cerr << "soak_bench: unknown option '" << s << "' (options: --json --iterations N --object NAME --particles M)\n";
      return 2;
    }
  }
  if (iterations < 20) {
    std::cerr << "soak_bench: --iterations must be at least 20\n";
    return 2;
  }
  const fs::path src = MCPL_SOURCE_DIR;
  const fs::path urdf = src / "data/objects" / object / (object + ".urdf");
  pose::ConfigureOptions o;
  o.particles = particles;
  o.iterations = iterations;
  const pose::Design d = pose::configure(model::load_urdf(urdf), urdf, o);
  const pose::Problem p = pose::make_problem(d, urdf.parent_path(), scene::read_toolparts(src / "data/scenes/annotations" / (object + "_0000000000_poses.yaml")));
  pose::GraphOptions go;
  go.run.executor = ExecutorKind::tbb;
  go.run.threads = 2;
  go.burst = 0;
  std::vector<double> rss, ms;
  const pose::EstimateResult r = pose::estimate_graph(p, go, [&](int it, double t, const std::vector<pose::Particle>&) {
    rss.push_back(rss_mb());
    ms.push_back(t);
    if (it % 100 == 0) std::cerr << "soak_bench: iteration " << it << "/" << iterations << ", " << std::fixed << std::setprecision(1) << rss.back() << " MB\n";
  });
  const std::size_t n = rss.size(), settle = 10;
  const double peak = *std::max_element(rss.begin() + settle, rss.end());
  nlohmann::json j = {{"object", object},
                      {"particles", particles},
                      {"iterations", n},
                      {"burst", pose::auto_burst(p)},
                      {"rss_mb_after_iteration_10", rss[settle - 1]},
                      {"rss_mb_after_iteration_100", rss[std::min<std::size_t>(99, n - 1)]},
                      {"rss_mb_after_last_iteration", rss.back()},
                      {"rss_mb_peak_after_iteration_10", peak},
                      {"growth_mb_after_iteration_10", rss.back() - rss[settle - 1]},
                      {"ms_per_iter_first_tenth", mean(ms, 1, n / 10)},
                      {"ms_per_iter_last_tenth", mean(ms, n - n / 10, n - 1)},
                      {"steady_ms_per_iter", pose::steady_ms(r.iteration_ms)},
                      {"output_hash", r.output_hash}};
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(2) << object << ", " << n << " iterations: resident " << rss[settle - 1] << " MB after the 10th, "
              << rss.back() << " MB after the last (peak " << peak << "); " << j["ms_per_iter_first_tenth"].get<double>() << " ms an iteration in the first tenth, "
              << j["ms_per_iter_last_tenth"].get<double>() << " in the last\n";
  }
  return 0;
}
