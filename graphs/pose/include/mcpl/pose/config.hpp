#pragma once
// The two configuration files of a pose-estimation design (the first paper's Fig. 6), made by
// `mcpl configure` from a URDF and a few knobs:
//   synth.yaml   — synthesize time: what the hardware is. Algorithm, raster cores per unary
//                  unit, pairwise-potential cores, raster-core memory (W x W), FIFO depths,
//                  number formats. Changing it means building another accelerator.
//   runtime.yaml — run time: how it is used. Particles, iterations, the object, likelihood,
//                  pairwise and jitter parameters, the seed. Trades runtime against accuracy.
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include "mcpl/model/model.hpp"
#include "mcpl/nbp/schedule.hpp"
#include "mcpl/raster/unary.hpp"

namespace mcpl::pose {

// A configuration file that cannot be used: the message names the file and the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Algorithm { nbp, rigid_pf, parts_pf };
std::string to_string(Algorithm a);
Algorithm parse_algorithm(const std::string& s);  // "nbp" | "pf" | "parts-pf"; ConfigError otherwise

constexpr int kMaxPixelStep = 8;

struct SynthConfig {
  Algorithm algorithm = Algorithm::nbp;
  std::string object;          // the URDF's robot name
  std::string urdf;            // absolute, or relative to the file's folder
  int raster_cores = 8;        // per unary unit
  int pairwise_cores = 1;      // 0 for objects whose graph has no neighbour of a neighbour
  // The raster cores see the frame through a sensor pixel_step times coarser (scene::decimate:
  // every pixel_step-th pixel of every pixel_step-th row, the intrinsics scaled): a quarter of
  // the pixels at 2, and the likelihood's shares hardly move (docs/pose.md).
  int pixel_step = 1;
  int raster_memory = 150;     // W: the raster core's window is W x W pixels (of the decimated frame)
  // Each part's mesh simplified as far as its surface stays within this of where it was (mm; 0:
  // the meshes as they are), then capped at triangle_budget triangles (0: no cap).
  double mesh_tolerance_mm = 0;
  std::size_t triangle_budget = 0;
  std::map<std::string, std::size_t> fifo_depths{{"default", 16}};  // by channel name; "default" for the rest
  // Per replicable stage, overriding raster_cores / pairwise_cores for that stage alone (what
  // `mcpl balance` writes): "<stream>/belief_unary", "<stream>/message_unary" (raster cores),
  // "<stream>/pairwise_core" (pairwise cores). make_problem checks every name.
  std::map<std::string, int> replicas;
  std::map<std::string, std::string> number_formats{{"pose", "ap_fixed<16,4>"}, {"depth", "ap_ufixed<12,2>"}, {"weight", "float"}};
};

struct PairwiseParams {
  double rotation_weight = 0.1;  // metres per radian in the pose distance
  double beta = 50.0;            // 1/m: how fast psi falls outside the joint's range
};

struct RuntimeConfig {
  int particles = 256;  // per directed edge (NBP) or per filter (PF)
  int iterations = 100;
  std::string object;
  std::string urdf;
  std::uint64_t seed = 1;
  double depth_threshold = 0.01;  // m: an inlier is within this of the observed depth
  raster::UnaryParams unary;
  PairwiseParams pairwise;
  nbp::JitterSchedule jitter;
};

struct Design {
  SynthConfig synth;
  RuntimeConfig runtime;
};

struct ConfigureOptions {
  Algorithm algorithm = Algorithm::nbp;
  int raster_cores = 8;
  int pairwise_cores = -1;  // -1: 1 if the graph has a node with two neighbours, else 0
  int raster_memory = 0;    // 0: from the largest part seen at view_distance, in pixel_step pixels
  int pixel_step = 3;       // the raster cores see every pixel_step-th pixel of every pixel_step-th row
  double view_distance = 0.7;
  // The meshes at the resolution the raster cores see them: simplified as far as their surface
  // moves by at most this fraction of a pixel (of the decimated frame: pixel_step camera pixels)
  // at view_distance (0: the meshes as they are).
  double mesh_tolerance_px = 0.5;
  int particles = 256;
  int iterations = 100;
  std::uint64_t seed = 1;
};

// The design `mcpl configure` makes for a model (defaults as the paper's Table 3).
Design configure(const model::ArticulatedModel& m, const std::filesystem::path& urdf, const ConfigureOptions& o);

void write_synth(const SynthConfig& c, const std::filesystem::path& file);
void write_runtime(const RuntimeConfig& c, const std::filesystem::path& file);
// Read and check: ConfigError naming the file and the key for a missing, malformed, out-of-range
// or non-finite value or an unknown key.
SynthConfig read_synth(const std::filesystem::path& file);
RuntimeConfig read_runtime(const std::filesystem::path& file);

}  // namespace mcpl::pose
