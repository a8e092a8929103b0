// kde_bench: the gaze KDE's peak search, ours (mcpl/vision/kde.hpp: only the pixels within the
// proven radius of a point) against the paper's full search of the points' bounding box, on
// windows of 11 aligned fixations (10 frames and the current one) at h = 1 px in a 1280 x 720
// frame: a tight fixation, the paper's "normal case" (within about 10 px), and scattered ones
// with saccades up to the whole frame. Both give the same pixel; the bench checks it.
//   ./bench/kde_bench [--json] [--cases N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mcpl/vision/kde.hpp"

namespace {

using mcpl::vision::GazePoint;
constexpr int kMax = 16, kMaxR = 24, kW = 1280, kH = 720, kPoints = 11;

struct Stats {
  std::vector<double> ours, full;
  std::size_t mismatches = 0;
};

double ms_since(std::chrono::steady_clock::time_point t0) { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(); }

double pct(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int cases = 200;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--cases") && i + 1 < argc) cases = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "kde_bench: unknown option '%s' (--json, --cases N)\n", argv[i]);
      return 1;
    }
  }
  std::mt19937_64 rng(2026);
  const char* kinds[] = {"tight (sigma 1 px)", "normal (sigma 5 px)", "one saccade across the frame", "scattered over the frame"};
  nlohmann::json out;
  out["points"] = kPoints;
  out["h_px"] = 1.0;
  double worst_ours = 0;
  for (int kind = 0; kind < 4; ++kind) {
    Stats st;
    // The full search of a frame-wide box takes seconds: fewer cases there.
    const int n_cases = kind >= 2 ? std::max(1, cases / 20) : cases;
    for (int c = 0; c < n_cases; ++c) {
      std::uniform_real_distribution<double> fx(0, kW - 1), fy(0, kH - 1);
      std::normal_distribution<double> g(0, kind == 0 ? 1.0 : 5.0);
      const double cx = fx(rng), cy = fy(rng);
      std::vector<GazePoint<double>> pts;
      for (int i = 0; i < kPoints; ++i) {
        double x = cx + g(rng), y = cy + g(rng);
        if ((kind == 2 && i == 3) || kind == 3) {
          x = fx(rng);
          y = fy(rng);
        }
        pts.push_back({std::clamp(x, 0.0, kW - 1.0), std::clamp(y, 0.0, kH - 1.0)});
      }
      auto t0 = std::chrono::steady_clock::now();
      const auto a = mcpl::vision::kde_peak<double, kMax, kMaxR>(pts.data(), kPoints, 1.0, kW, kH);
      st.ours.push_back(ms_since(t0));
      t0 = std::chrono::steady_clock::now();
      const auto b = mcpl::vision::kde_full_search<double, kMax>(pts.data(), kPoints, 1.0, kW, kH);
      st.full.push_back(ms_since(t0));
      if (a.x != b.x || a.y != b.y || !a.exact) ++st.mismatches;
    }
    worst_ours = std::max(worst_ours, pct(st.ours, 1.0));
    nlohmann::json k = {{"scatter", kinds[kind]},
                        {"cases", n_cases},
                        {"ours_ms_p50", pct(st.ours, 0.5)},
                        {"ours_ms_p99", pct(st.ours, 0.99)},
                        {"ours_ms_max", pct(st.ours, 1.0)},
                        {"full_search_ms_p50", pct(st.full, 0.5)},
                        {"full_search_ms_max", pct(st.full, 1.0)},
                        {"different_pixel", st.mismatches}};
    out["scatters"].push_back(k);
    if (!json)
      std::printf("%-30s %4d cases: ours %.4f ms median, %.4f ms p99, %.4f ms worst; full search %.3f ms median, %.3f ms worst; %zu different\n",
                  kinds[kind], n_cases, pct(st.ours, 0.5), pct(st.ours, 0.99), pct(st.ours, 1.0), pct(st.full, 0.5), pct(st.full, 1.0), st.mismatches);
  }
  out["kde_worst_ms"] = worst_ours;
  if (json) std::printf("%s\n", out.dump(2).c_str());
  else std::printf("worst of ours: %.4f ms\n", worst_ours);
  return 0;
}
