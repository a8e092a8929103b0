// The draws of the estimators, each from its keyed stream (particle_rng): the initial belief
// (Section 5.1, and the mask's frame), the belief sampler's draw, the pairwise sampler's.
#include "mcpl/pose/problem.hpp"

#include <algorithm>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/nbp/schedule.hpp"

namespace mcpl::pose {

namespace {
// One draw of the initialisation's proposal for particle i of a node, from g: the kernel of
// nodes/nbp/kernels/mcpl/nbp/proposal.hpp on the node's configuration.
Particle init_draw(const Problem& p, std::size_t node, std::size_t i, Rng& g) {
  return nbp::init_proposal(proposal_config(p.nodes[node]), p.nodes[node].mask.data(), static_cast<int>(i), g);
}
}  // namespace

nbp::ProposalConfig<double> proposal_config(const Node& n) {
  nbp::ProposalConfig<double> c{};
  c.camera = n.unary->camera;
  c.pixels = static_cast<int>(n.mask.size());
  c.depth_offset = n.depth_offset;
  c.centre = geometry::vec3_from_eigen(n.centre);
  c.orientations = static_cast<int>(std::min<std::size_t>(4, n.mask_orientations.size()));
  for (int k = 0; k < c.orientations; ++k) c.orientation[k] = n.mask_orientations[static_cast<std::size_t>(k)];
  const Eigen::Vector3d point = n.mask_centroid + n.depth_offset * n.mask_centroid.normalized();
  c.mask_point = geometry::vec3_from_eigen(point);
  return c;
}

nbp::BeliefSampleConfig<double> belief_sample_config(const Problem& p, std::size_t stream, int iteration) {
  const nbp::JitterSchedule& js = p.design.runtime.jitter;
  const Stream& s = p.streams[stream];
  nbp::BeliefSampleConfig<double> c{};
  c.sigma_t = js.translation(iteration - 1);
  c.sigma_r = js.rotation(iteration - 1);
  c.reinit = js.reinit(iteration - 1);
  c.pairwise = s.pairwise;
  c.s_is_parent = s.s_is_parent;
  c.joint = s.joint;
  return c;
}

std::vector<Particle> initial_belief(const Problem& p, std::size_t node) {
  const auto m = static_cast<std::size_t>(p.particles());
  std::vector<Particle> out(m);
  for (std::size_t i = 0; i < m; ++i) {
    Rng g = particle_rng(p.seed(), Draw::init, node, 0, i);
    out[i] = init_draw(p, node, i, g);
  }
  return out;
}

Particle sample_from_belief(const Problem& p, std::size_t stream, int iteration, std::size_t i, const Particle& b, const Particle* neighbour) {
  Rng g = particle_rng(p.seed(), Draw::belief_sampler, stream, iteration, i);
  const Node& to = p.nodes[p.streams[stream].to];
  return nbp::belief_sample(belief_sample_config(p, stream, iteration), proposal_config(to), to.mask.data(), static_cast<int>(i), b,
                            neighbour != nullptr, neighbour ? *neighbour : b, g);
}

Particle sample_compatible(const Problem& p, std::size_t stream, int iteration, std::size_t i, const Particle& mu) {
  const Stream& s = p.streams[stream];
  Rng g = particle_rng(p.seed(), Draw::pairwise_sampler, stream, iteration, i);
  return nbp::pairwise_sample(s.joint, mu, s.s_is_parent, g);
}

}  // namespace mcpl::pose
