#pragma once
// A pose-estimation problem: a design (synth.yaml + runtime.yaml), the object it names and one
// observed frame, turned into what every estimator — the streamed graph and the fused loop
// alike — works on:
//   nodes    the hidden variables: one per part (NBP, part-based PF) or one for the whole
//            object at its default articulation (rigid PF); each with its unary unit's setup
//            and its mask pixels for the initialisation;
//   streams  the message streams: for NBP one per directed edge t -> s (the message m_ts about
//            X_s, Fig. 2's three datastreams), for the particle filters one per node, its own
//            loop (s -> s: no pairwise sampler, no neighbours; the belief unary is the weight).
// Both estimators draw every random number from keyed streams (particle_rng), so their results
// agree bit for bit whatever runs them.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/pose/draws.hpp"
#include "mcpl/nbp/init.hpp"
#include "mcpl/nbp/pairwise.hpp"
#include "mcpl/nbp/proposal.hpp"
#include "mcpl/pose/config.hpp"
#include "mcpl/raster/unary_unit.hpp"
#include "mcpl/runtime/rng.hpp"
#include "mcpl/scene/frame.hpp"

namespace mcpl::pose {

using Particle = geometry::DualQuat<double>;  // camera_T_node

struct Node {
  std::string name;
  std::shared_ptr<const raster::UnarySetup> unary;
  std::vector<nbp::MaskPixel> mask;  // the node's segmented pixels with a depth reading
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding-box centre, node frame
  double depth_offset = 0;           // surface to centre along the ray, for the initialisation
  // The orientations that put the mesh's principal axes on the mask's (the four proper sign
  // choices), and where the mask's points centre; empty when the mask is too small to say.
  std::vector<geometry::Quat<double>> mask_orientations;
  Eigen::Vector3d mask_centroid = Eigen::Vector3d::Zero();
  std::vector<std::size_t> incoming; // the streams whose messages are about this node
};

struct Stream {
  std::string name;          // "t->s" with the parts' names; the node's name for a filter
  std::size_t to = 0;        // s: the node the message is about (its particles are X_s)
  std::size_t from = 0;      // t: the node that weighs them (== to for a filter)
  bool pairwise = false;     // Datastream1: a compatible X_t is drawn and weighed by phi_t
  nbp::JointModel<double> joint;  // the joint between s and t (pairwise only)
  bool s_is_parent = false;  // the joint runs from s to t
  // Datastream2: the streams u -> t (u in rho(t) \ s) whose previous messages weigh mu_ts.
  std::vector<std::size_t> neighbours;
};

// How an estimate of the nodes becomes each model part's pose: part = node * node_T_part.
struct PartMap {
  std::string name;
  std::size_t node = 0;
  Eigen::Isometry3d node_T_part = Eigen::Isometry3d::Identity();
};

struct Problem {
  Design design;
  std::filesystem::path synth_file, runtime_file;
  model::ArticulatedModel model;
  scene::Frame frame;  // as the design's sensor sees it (synth.yaml's pixel_step)
  cv::Mat picture;     // the frame's colour (or depth) image at the camera's resolution, for overlays
  scene::Camera picture_camera;
  std::vector<Node> nodes;
  std::vector<Stream> streams;
  std::vector<PartMap> parts;  // one per model part, in the model's order

  int particles() const { return design.runtime.particles; }
  int iterations() const { return design.runtime.iterations; }
  std::uint64_t seed() const { return design.runtime.seed; }

  // The observation the unary units read (kept alive here; UnarySetup points into them).
  std::vector<double> depth_m;
  std::vector<std::uint16_t> labels;  // remapped for the rigid filter (every part -> its node)
};

// Loads the object named by the design (its URDF, relative to the runtime file) and the frame at
// `scene` (any file of a ToolParts frame, or its prefix), checks them against each other and
// builds the nodes and streams for the design's algorithm. Errors (ConfigError, SceneError,
// model::ModelError) name the file and what is wrong.
Problem make_problem(const std::filesystem::path& synth_file, const std::filesystem::path& runtime_file,
                     const std::filesystem::path& scene, const model::LoadOptions& load = {});
Problem make_problem(const Design& design, const std::filesystem::path& design_dir, const scene::Frame& frame,
                     const model::LoadOptions& load = {});
// The design's two files, checked against each other, and its object's URDF (resolved as above),
// without a frame: for commands that make the frame themselves (`mcpl lower` without --scene).
Design read_design(const std::filesystem::path& synth_file, const std::filesystem::path& runtime_file);
std::filesystem::path urdf_of(const Design& d, const std::filesystem::path& runtime_file);

// A stage the design may replicate: its name (as the graph names it), the kind of its cores,
// the synth.yaml key that sets it for every stage and that key's count, and its count in this
// design (synth.yaml's replicas for it, else the key's).
struct ReplicableStage {
  std::string name, kind, synth_key;
  int synth_wide = 1;
  int replicas = 1;
  // The pairwise cores each take every job and do 1/P of it (split); the raster cores take
  // the particles in turn (replicate()'s round robin).
  bool split = false;
};
// "<stream>/belief_unary" and "<stream>/message_unary" (raster cores), "<stream>/pairwise_core"
// (pairwise cores), with synth.yaml's per-stage replicas applied.
std::vector<ReplicableStage> replicable_stages(const Problem& p);
// synth.yaml's replicas for `stage`, else `fallback` (raster_cores or pairwise_cores).
int stage_replicas(const Problem& p, const std::string& stage, int fallback);

// The random stream of one draw site: particle_rng (mcpl/pose/draws.hpp, shared with the HLS build).

// The initial belief of a node (Section 5.1): M particles whose centres sit at back-projected
// mask pixels, pushed by depth_offset along the ray, with random orientations — and, where the
// mask is large enough to have principal axes, half of them instead at the mask's centroid with
// the mesh's principal axes turned onto the mask's (each of the four sign choices, with noise).
std::vector<Particle> initial_belief(const Problem& p, std::size_t node);

// The belief sampler's draw for particle i of stream e at iteration n (1-based): belief
// particle i of s with the annealed jitter — or, with the schedule's reinit share, a fresh
// proposal: half the time the initialisation's (the segmentation), half the time, where the
// stream has a joint, the neighbour's: a pose of s compatible with particle i of bel_t (null for
// a filter's stream).
Particle sample_from_belief(const Problem& p, std::size_t stream, int iteration, std::size_t i, const Particle& belief_particle,
                            const Particle* neighbour_particle);

// The kernels' configuration of the belief sampler: a node's proposal (its mask's frame, its
// centre; the mask pixels are Node::mask), and stream e's draw at iteration n (the annealed
// jitter and reinit share of the schedule, the joint).
nbp::ProposalConfig<double> proposal_config(const Node& n);
nbp::BeliefSampleConfig<double> belief_sample_config(const Problem& p, std::size_t stream, int iteration);

// The pairwise sampler: a compatible pose of t for mu_ts.
Particle sample_compatible(const Problem& p, std::size_t stream, int iteration, std::size_t i, const Particle& mu);

// Datastream2 for one mu_ts: prod over the neighbour messages of the adder tree of
// w_ut^(j) psi(mu_ts, mu_ut^(j)), the cores' partitions written into `slots` (scratch of M).
struct Message;
double neighbour_weight(const Problem& p, std::size_t stream, const Particle& mu, const std::vector<const Message*>& neighbours,
                        int cores, std::vector<double>& slots);

// A message as the message memory keeps it: M particles of X_s, their weights w_ts
// normalised to sum 1 (uniform when none carries weight), and phi_s of each (Datastream0).
struct Message {
  std::vector<Particle> particles;
  std::vector<double> weights;
  std::vector<double> belief_unary;
};

// The message before the first iteration: the initial belief of s with uniform weights.
Message initial_message(const Problem& p, std::size_t stream);

// Normalises w (sum 1); all-zero or unusable weights become uniform.
void normalise_weights(std::vector<double>& w);

// One node's belief update (Algorithm 2) over its incoming messages; also the estimate: the
// particle of largest combined weight. Returns false (belief and estimate untouched) when no
// particle carries weight.
bool update_belief(const Problem& p, std::size_t node, int iteration, const std::vector<const Message*>& incoming,
                   std::vector<Particle>& belief, Particle& estimate, double& estimate_weight);

// A hash of the final beliefs (every node's particles, in order, as bytes).
std::uint64_t belief_hash(const std::vector<std::vector<Particle>>& beliefs);

}  // namespace mcpl::pose
