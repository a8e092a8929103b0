// hw_calibration: the hardware model's free constants fitted to the first paper's measured
// times, and what the fitted model then predicts for designs the fit did not see
// (docs/hardware-model.md).
//
// Fit on: the rigid-body particle filter with 16 raster cores on the six tools (Table 4) and the
// NBP fixed design (8 raster cores per unary unit, 1 pairwise core, one window for every tool),
// whose mean over the six tools is about 14.0 ms (65.73 mJ at 4.7 W, Table 2). The free
// constants: the raster core's cycles per fragment, per window cell and per particle (latency);
// every other price stays the pipelines' II=1. Objective: the sum of squared log ratios, model
// to paper. Then predict, unfitted: the part-based filter with 16 raster cores (Table 4), the
// NBP times per tool, and NBP with 1, 2 and 4 pairwise cores. The paper's accelerator is the
// shared datapath (mcpl/pose/hw_model.hpp: one datapath takes the streams in turn).
//
// Power: the static part and the dynamic coefficient (mcpl/hw/power.hpp) solved from the NBP
// fixed design's 4.7 W (Table 2) and the rigid filter's 3.1 W (Table 4), each on the mean of its
// six tools' resources; checked on the part-based filter (3.1 W in the paper); then the energy
// saving of each tool's own configuration (its window) over the fixed design (Table 3, Fig. 11:
// 20-30 % in the paper).
//
//   ./bench/hw_calibration [--json] [--iterations N] [--particles M] [--rounds R]
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>

#include "mcpl/hw/power.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/scene/toolparts.hpp"

namespace fs = std::filesystem;
using namespace mcpl;

namespace {

const fs::path kSource = MCPL_SOURCE_DIR;
const std::vector<std::string> kTools{"clamp", "grey_pliers", "red_pliers", "longnose_pliers", "screwdriver", "flashlight"};
// Table 4 of the first paper, ms per iteration, 16 raster cores.
const std::map<std::string, double> kRigidPf{{"clamp", 8.15}, {"grey_pliers", 2.05}, {"red_pliers", 2.1}, {"longnose_pliers", 3.2}, {"screwdriver", 1.6}, {"flashlight", 3.1}};
const std::map<std::string, double> kPartsPf{{"clamp", 15.7}, {"grey_pliers", 3.4}, {"red_pliers", 3.4}, {"longnose_pliers", 6.7}, {"screwdriver", 3.0}, {"flashlight", 3.2}};
constexpr double kNbpMean = 65.73 / 4.7;  // Table 2: energy / power, ms

struct Design {
  std::string tool, what;
  pose::Problem problem;
  ServiceRecord record;
  pose::Architecture arch = pose::Architecture::shared;
};

pose::Problem problem(const std::string& tool, pose::Algorithm a, int particles, int iterations, int raster_cores, int pairwise_cores, int window) {
  const fs::path urdf = kSource / "data/objects" / tool / (tool + ".urdf");
  pose::ConfigureOptions o;
  o.algorithm = a;
  o.particles = particles;
  o.iterations = iterations;
  o.raster_cores = raster_cores;
  o.pairwise_cores = pairwise_cores;
  o.raster_memory = window;
  // The meshes as they are: the fit is against the paper's FPGA times, and the fitted prices
  // (docs/hardware-model-calibration.json) were made with the full meshes; configure's default
  // simplification would change every count the fit sees.
  o.mesh_tolerance_px = 0;
  o.pixel_step = 1;  // and at the camera's resolution, likewise
  const pose::Design d = pose::configure(model::load_urdf(urdf), urdf, o);
  return pose::make_problem(d, urdf.parent_path(), scene::read_toolparts(kSource / "data/scenes/annotations" / (tool + "_0000000000_poses.yaml")));
}

struct Constants {
  double per_fragment = 1, per_window_cell = 1, latency = 100;
};
pose::CycleModel model_of(const Constants& c) {
  pose::CycleModel m;
  m.per_fragment = c.per_fragment;
  m.per_window_cell = c.per_window_cell;
  m.window_passes = 1;
  m.raster_latency = c.latency;
  return m;
}
double ms(const Design& d, const Constants& c) {
  return pose::predict_hardware(d.problem, d.record, model_of(c), hw::xczu9eg(), d.arch).timing.ms_per_iteration;
}

// Golden-section search of f on [lo, hi].
double golden(const std::function<double(double)>& f, double lo, double hi, int steps = 24) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = lo, b = hi, x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < steps; ++i) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    }
  }
  return (a + b) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int iterations = 4, particles = 256, rounds = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") json = true;
    else if (a == "--iterations" && i + 1 < argc) iterations = std::stoi(argv[++i]);
    else if (a == "--particles" && i + 1 < argc) particles = std::stoi(argv[++i]);
    else if (a == "--rounds" && i + 1 < argc) rounds = std::stoi(argv[++i]);
    else {
      std::cerr << "hw_calibration: unknown option '" << a << "' (options: --json --iterations N --particles M --rounds R)\n";
      return 2;
    }
  }
  // The fixed design's one window: the largest any tool's configuration asks for.
  int fixed_window = 0;
  for (const auto& t : kTools) fixed_window = std::max(fixed_window, problem(t, pose::Algorithm::nbp, 8, 1, 8, -1, 0).design.synth.raster_memory);
  std::vector<Design> pf, parts, nbp;
  for (const auto& t : kTools) {
    std::cerr << "hw_calibration: recording " << t << " (rigid PF, part-based PF, NBP)\n";
    for (auto [list, a, rc] : {std::tuple{&pf, pose::Algorithm::rigid_pf, 16}, std::tuple{&parts, pose::Algorithm::parts_pf, 16}, std::tuple{&nbp, pose::Algorithm::nbp, 8}}) {
      Design d{t, pose::to_string(a), problem(t, a, particles, iterations, rc, a == pose::Algorithm::nbp ? -1 : 0, a == pose::Algorithm::nbp ? fixed_window : 0), {}};
      d.record = pose::record_for_hardware(d.problem);
      list->push_back(std::move(d));
    }
  }
  const auto loss = [&](const Constants& c) {
    double l = 0, nbp_sum = 0;
    for (const auto& d : pf) l += std::pow(std::log(ms(d, c) / kRigidPf.at(d.tool)), 2);
    for (const auto& d : nbp) nbp_sum += ms(d, c);
    return l + std::pow(std::log(nbp_sum / static_cast<double>(nbp.size()) / kNbpMean), 2);
  };
  Constants c;
  std::cerr << "hw_calibration: fitting (loss " << loss(c) << " unfitted)\n";
  for (int round = 0; round < rounds; ++round) {
    c.per_fragment = std::exp(golden([&](double x) { Constants k = c; k.per_fragment = std::exp(x); return loss(k); }, std::log(0.05), std::log(30.0)));
    c.per_window_cell = golden([&](double x) { Constants k = c; k.per_window_cell = x; return loss(k); }, 0, 3);
    c.latency = golden([&](double x) { Constants k = c; k.latency = x; return loss(k); }, 0, 40000);
    std::cerr << "  round " << round + 1 << ": per fragment " << c.per_fragment << ", per window cell " << c.per_window_cell << ", latency " << c.latency
              << ", loss " << loss(c) << "\n";
  }
  nlohmann::json out = {{"particles", particles}, {"iterations", iterations}, {"fixed_window", fixed_window}};
  out["fitted"] = {{"per_fragment", c.per_fragment}, {"per_window_cell", c.per_window_cell}, {"raster_latency", c.latency}, {"loss", loss(c)}};
  const auto table = [&](const std::vector<Design>& ds, const std::map<std::string, double>* paper) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& d : ds) {
      nlohmann::json r = {{"tool", d.tool}, {"window", d.problem.design.synth.raster_memory}, {"model_ms", ms(d, c)}};
      if (paper) {
        r["paper_ms"] = paper->at(d.tool);
        r["ratio"] = ms(d, c) / paper->at(d.tool);
      }
      rows.push_back(r);
    }
    return rows;
  };
  out["rigid_pf_fit"] = table(pf, &kRigidPf);
  out["parts_pf_predicted"] = table(parts, &kPartsPf);
  out["nbp_fixed"] = table(nbp, nullptr);
  double nbp_mean = 0;
  for (const auto& d : nbp) nbp_mean += ms(d, c) / static_cast<double>(nbp.size());
  out["nbp_fixed_mean_ms"] = nbp_mean;
  out["nbp_paper_mean_ms"] = kNbpMean;
  // Pairwise cores on the clamp's NBP: 1, 2, 4 (Fig. 12: rasterisation is the critical path).
  nlohmann::json cores = nlohmann::json::array();
  for (int pc : {1, 2, 4}) {
    Design d{"clamp", "nbp", problem("clamp", pose::Algorithm::nbp, particles, iterations, 8, pc, fixed_window), {}};
    d.record = pose::record_for_hardware(d.problem);
    cores.push_back({{"pairwise_cores", pc}, {"model_ms", ms(d, c)}});
  }
  out["clamp_nbp_pairwise_cores"] = cores;
  // Power.
  const auto mean_units = [&](const std::vector<Design>& ds) {
    hw::PowerModel pm;
    double u = 0;
    for (const auto& d : ds) u += pm.units(pose::predict_resources(d.problem, hw::xczu9eg(), d.arch).total) / static_cast<double>(ds.size());
    return u;
  };
  const double u_nbp = mean_units(nbp), u_pf = mean_units(pf), u_parts = mean_units(parts);
  hw::PowerModel pm;
  if (!(u_nbp > u_pf)) {
    std::cerr << "hw_calibration: the NBP design does not use more resources than the filter's; cannot fit power\n";
    return 1;
  }
  // The line through both points; a static part below zero is not a device, so then the static
  // part is held at zero and the coefficient is the least-squares one through the origin.
  pm.dynamic_w_per_unit = (4.7 - 3.1) / (u_nbp - u_pf);
  pm.static_w = 3.1 - pm.dynamic_w_per_unit * u_pf;
  const double two_point_static = pm.static_w;
  if (pm.static_w < 0) {
    pm.static_w = 0;
    pm.dynamic_w_per_unit = (4.7 * u_nbp + 3.1 * u_pf) / (u_nbp * u_nbp + u_pf * u_pf);
  }
  out["power_fitted"] = {{"static_w", pm.static_w},
                         {"dynamic_w_per_unit", pm.dynamic_w_per_unit},
                         {"two_point_static_w", two_point_static},
                         {"nbp_units", u_nbp},
                         {"pf_units", u_pf},
                         {"nbp_w", pm.static_w + pm.dynamic_w_per_unit * u_nbp},
                         {"pf_w", pm.static_w + pm.dynamic_w_per_unit * u_pf}};
  out["parts_pf_power_predicted_w"] = pm.static_w + pm.dynamic_w_per_unit * u_parts;
  // Table 3: each tool's own window against the fixed design's one.
  nlohmann::json saving = nlohmann::json::array();
  for (std::size_t i = 0; i < kTools.size(); ++i) {
    const Design& fixed = nbp[i];
    Design own{kTools[i], "nbp", problem(kTools[i], pose::Algorithm::nbp, particles, iterations, 8, -1, 0), {}};
    own.record = pose::record_for_hardware(own.problem);
    const auto energy = [&](const Design& d) {
      const double w = pm.watts(pose::predict_resources(d.problem, hw::xczu9eg(), d.arch).total, 200);
      return std::pair{w, w * ms(d, c)};  // mJ
    };
    const auto [wf, ef] = energy(fixed);
    const auto [wo, eo] = energy(own);
    saving.push_back({{"tool", kTools[i]},
                      {"fixed_window", fixed.problem.design.synth.raster_memory},
                      {"own_window", own.problem.design.synth.raster_memory},
                      {"fixed_w", wf},
                      {"fixed_mj", ef},
                      {"own_w", wo},
                      {"own_mj", eo},
                      {"saving", 1 - eo / ef}});
  }
  out["table3_energy_saving"] = saving;
  if (json) {
    std::cout << out.dump(1) << "\n";
    return 0;
  }
  std::cout << "power: " << out["power_fitted"].dump() << ", part-based PF predicted " << out["parts_pf_power_predicted_w"].get<double>() << " W (paper 3.1)\n";
  for (const auto& r : saving) std::cout << "  energy saving " << r["tool"].get<std::string>() << ": " << r["saving"].get<double>() * 100 << " %\n";
  std::cout << std::fixed << std::setprecision(2) << "fitted: " << out["fitted"].dump() << "\n";
  for (const char* k : {"rigid_pf_fit", "parts_pf_predicted", "nbp_fixed"}) {
    std::cout << k << ":\n";
    for (const auto& r : out[k])
      std::cout << "  " << std::setw(16) << r["tool"].get<std::string>() << "  W " << r["window"] << "  model " << r["model_ms"].get<double>() << " ms"
                << (r.contains("paper_ms") ? "  paper " + std::to_string(r["paper_ms"].get<double>()) + " ms  ratio " + std::to_string(r["ratio"].get<double>()) : "")
                << "\n";
  }
  std::cout << "nbp fixed mean " << nbp_mean << " ms (paper " << kNbpMean << ")\nclamp nbp by pairwise cores: " << cores.dump() << "\n";
  return 0;
}
