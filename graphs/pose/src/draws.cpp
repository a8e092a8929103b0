// The draws of the estimators, each from its keyed stream (particle_rng): the initial belief
// (Section 5.1, and the mask's frame), the belief sampler's draw, the pairwise sampler's.
#include "mcpl/pose/problem.hpp"

#include <span>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/nbp/schedule.hpp"

namespace mcpl::pose {

namespace {
// One draw of the initialisation's proposal for particle i of a node, from g.
Particle init_draw(const Problem& p, std::size_t node, std::size_t i, Rng& g) {
  const Node& n = p.nodes[node];
  constexpr double kRotationNoise = 0.15, kTranslationNoise = 0.01;  // rad, m: around the mask's frame
  Particle x;
  if (!n.mask_orientations.empty() && i % 2 == 1) {
    // The mask's frame: its centroid pushed back to the part's centre, one of the four
    // orientations, with a little noise.
    const geometry::Quat<double>& q = n.mask_orientations[(i / 2) % n.mask_orientations.size()];
    const Eigen::Vector3d c = n.mask_centroid + n.depth_offset * n.mask_centroid.normalized();
    x = geometry::perturb(geometry::from_rotation_translation(q, geometry::vec3_from_eigen(c)), g, kTranslationNoise, kRotationNoise);
  } else {
    nbp::init_from_mask(std::span<const nbp::MaskPixel>(n.mask), n.unary->camera, n.depth_offset, g, std::span<Particle>(&x, 1));
  }
  // Both put the frame's origin at the point; the point is the part's centre.
  const geometry::Vec3<double> centre = geometry::vec3_from_eigen(n.centre);
  return geometry::from_rotation_translation(x.real, geometry::translation(x) - geometry::rotate(x.real, centre));
}
}  // namespace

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
  const nbp::JitterSchedule& js = p.design.runtime.jitter;
  const Stream& s = p.streams[stream];
  if (g.uniform() < js.reinit(iteration - 1)) {
    // Fresh hypotheses: what the mask says, or what a neighbour's belief says through the joint
    // (a part whose neighbours are found is pulled to where they say it must be).
    if (neighbour && s.pairwise && g.uniform() < 0.5)
      return nbp::jitter(nbp::pairwise_sample(s.joint, *neighbour, !s.s_is_parent, g), g, js, iteration - 1);
    return init_draw(p, s.to, i, g);
  }
  return nbp::jitter(b, g, js, iteration - 1);
}

Particle sample_compatible(const Problem& p, std::size_t stream, int iteration, std::size_t i, const Particle& mu) {
  const Stream& s = p.streams[stream];
  Rng g = particle_rng(p.seed(), Draw::pairwise_sampler, stream, iteration, i);
  return nbp::pairwise_sample(s.joint, mu, s.s_is_parent, g);
}

}  // namespace mcpl::pose
