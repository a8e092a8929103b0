#pragma once
// Design-space exploration of the pose accelerator (`mcpl dse`, docs/hardware-model.md): every
// configuration of a sweep (algorithm, raster cores per unary unit, pairwise cores, raster-core
// memory, particles, datapath) predicted on the FPGA — time per iteration, power, energy per
// iteration, resources and whether they fit — and, measured on the CPU in fixed point, the
// accuracy it reaches on the frame.
//
// What is run and what is replayed: accuracy and the recorded work depend on the algorithm, the
// particles and the window only, so each distinct (algorithm, particles, window) is run twice on
// the CPU — once in the paper's fixed point for its accuracy, once as the graph recording its
// service for the hardware model — and every core count is then the priced record rewritten for
// its replicas (with_design_cores) and replayed. Nothing is run again per core count.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/hw/device.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/scene/frame.hpp"

namespace mcpl::pose {

struct DseSpace {
  std::vector<Algorithm> algorithms{Algorithm::nbp, Algorithm::parts_pf, Algorithm::rigid_pf};
  std::vector<int> raster_cores{1, 2, 4, 8, 16};
  std::vector<int> pairwise_cores{0, 1, 2, 4};
  std::vector<int> raster_memory{70, 80, 150};
  std::vector<int> particles{64, 128, 256};
  // One pixel step for the whole sweep (the windows above are in its pixels); 1 is the
  // resolution the hardware model was fitted at (docs/hardware-model.md).
  int pixel_step = 1;
  std::vector<Architecture> architectures{Architecture::shared};
  int iterations = 20;  // of the accuracy run and of the recorded run
  std::uint64_t seed = 1;
  int threads = 0;      // of the fixed-point accuracy runs (0: one per core)
};

// Checks a sweep against the frame before anything runs: std::invalid_argument naming the
// option and the value for an empty list, a core count below its minimum (raster 1, pairwise 0),
// particles below 1, a raster memory below 8 or larger than the image, iterations below 1.
void check_space(const DseSpace& s, const scene::Frame& frame);

struct DseConfig {
  Algorithm algorithm = Algorithm::nbp;
  int raster_cores = 8, pairwise_cores = 1, raster_memory = 150, particles = 256;
  Architecture architecture = Architecture::shared;
  std::string name() const;  // "nbp rc8 pc1 w150 m256 shared"
};

struct DseAccuracy {
  bool has_truth = false;  // the frame has ground truth for every part
  bool success = false;    // every part's ADD-S under kSuccessAddSCm
  double error_cm = std::numeric_limits<double>::quiet_NaN();  // the worst part's ADD-S
  double trans_cm = std::numeric_limits<double>::quiet_NaN();  // the worst part's translation error
  double rot_deg = std::numeric_limits<double>::quiet_NaN();   // the worst part's rotation error (symmetry-aware)
  double cpu_ms_per_iteration = 0;                             // the fixed-point run's, median
};

struct DsePoint {
  DseConfig config;
  // Not evaluated, and why (the object needs a pairwise core and the configuration has none).
  std::string skipped;
  bool deadlocked = false;
  std::string deadlock;
  double ms_per_iteration = 0, watts = 0, mj_per_iteration = 0;
  hw::Resources resources;
  bool fits = true;
  std::string overflow;    // the overflowing resources, "; "-joined
  std::string bottleneck;  // the stage with the most cycles on the critical path
  DseAccuracy accuracy;
  bool pareto = false;     // on the front of (time, energy, error) among the usable points
  std::string paper;       // the first paper's configuration this is ("Table 3", "Table 4", "fixed design"), or empty
  // Evaluated, fits and does not deadlock: a design one could build.
  bool usable() const { return skipped.empty() && !deadlocked && fits; }
};

// Called as the exploration goes: configurations done, of how many, the seconds it expects
// still to take (negative until a CPU run has been timed) and what it is doing now. The CPU runs
// are nearly all of the time, so the estimate scales the measured ones to the runs left.
using DseProgress = std::function<void(std::size_t done, std::size_t total, double seconds_left, const std::string& what)>;

struct DseResult {
  std::string object, frame;
  DseSpace space;
  std::vector<DsePoint> points;  // in sweep order
  int fixed_window = 0;          // the window configure chooses for the object (the fixed design's)
  double seconds = 0;            // wall time of the exploration
  std::size_t cpu_runs = 0;      // fixed-point runs and recorded runs made
};

// Explores `space` for the object of `urdf` on `frame`. The designs are configure()'s for each
// configuration (the object's defaults otherwise), relative to the URDF's folder.
DseResult explore(const std::filesystem::path& urdf, const scene::Frame& frame, const DseSpace& space, const model::LoadOptions& load = {},
                  const DseProgress& progress = {}, const CycleModel& m = {}, const hw::Device& device = hw::xczu9eg());

// Marks the Pareto front: the usable points no other usable point matches or beats in time,
// energy and error at once (with no ground truth, in time and energy).
void mark_pareto(std::vector<DsePoint>& points);

// --pick: comma-separated criteria over time (ms), energy (mJ), power (W) and accuracy (the
// error, cm): "time=10ms" (at most), "energy=min" (the least). Of the usable points that meet
// every bound, the one least in the first "min" criterion, ties by the next, then by energy,
// time and error. std::invalid_argument naming the criterion for one not understood.
struct PickCriterion {
  std::string quantity;  // time, energy, power, accuracy
  bool minimise = false;
  double bound = 0;      // in ms, mJ, W or cm
};
std::vector<PickCriterion> parse_pick(const std::string& text);
// The chosen point, or nullopt with `why` saying the closest any point came to the bounds.
std::optional<std::size_t> pick(const std::vector<DsePoint>& points, const std::vector<PickCriterion>& criteria, std::string& why);

// The design of a point, as configure() makes it, ready for write_synth / write_runtime.
Design design_of(const DseResult& r, const std::filesystem::path& urdf, const DseConfig& c, const model::LoadOptions& load = {});

std::string dse_csv(const DseResult& r);
nlohmann::json dse_json(const DseResult& r);
// The Pareto front as a table, fastest first.
std::string pareto_text(const DseResult& r);
// Runtime against power, one colour per algorithm, the front ringed and joined, the paper's
// configurations labelled (Fig. 12 of the first paper).
void write_dse_plots(const DseResult& r, const std::filesystem::path& svg, const std::filesystem::path& png);

}  // namespace mcpl::pose
