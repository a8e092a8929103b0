#pragma once
// The belief sampler (the first paper's Fig. 2, its first unit) as kernels: the fresh proposal
// from the segmentation (the initialisation's draw, Section 5.1) and the sampler's draw for one
// particle, which jitters the belief or, with the annealed reinit share, proposes afresh.
//
// Kernels: C++14, no allocation, no loops; the number type S through numeric::traits. The mask
// pixels are a memory the caller owns (m_axi on the FPGA); a draw reads one of them.
#include "mcpl/geometry/random.hpp"
#include "mcpl/nbp/pairwise.hpp"
#include "mcpl/nbp/sampling.hpp"
#include "mcpl/raster/rasterizer.hpp"

namespace mcpl {
namespace nbp {

// A pixel of a part's mask with its depth reading (metres).
template <class S>
struct MaskPixelOf {
  int u, v;
  S z;
};

// What the proposal of one node needs, fixed per frame (computed once on the host). The pose
// format P holds the poses; the back-projection of a pixel runs in C, which must hold pixel
// indices and focal lengths (hundreds: 11 integer bits or more) and depths.
template <class P, class C = P>
struct ProposalConfig {
  raster::Intrinsics<C> camera;
  int pixels;              // mask pixels with a depth reading (0: the part is not seen)
  C depth_offset;          // surface to centre along the ray
  Vec3<P> centre;          // the part's bounding-box centre, node frame
  // The mask's frame, where the mask is large enough to have principal axes: its centroid pushed
  // back by depth_offset along the ray, and the orientations that put the mesh's axes on the
  // mask's (up to the four proper sign choices; 0 when there is no frame).
  int orientations;
  Quat<P> orientation[4];
  Vec3<P> mask_point;
};

// The noise around the mask's frame: metres and radians.
template <class S>
inline S proposal_translation_noise() {
  return numeric::lit<S>(0.01);
}
template <class S>
inline S proposal_rotation_noise() {
  return numeric::lit<S>(0.15);
}

// The initialisation's proposal for particle i of a node. Odd particles of a node with a mask
// frame sit at that frame (orientation (i / 2) mod n) with a little noise; the others at the
// back-projected depth of a random mask pixel with a uniformly random orientation. Either puts
// the frame's origin at the point, which is the part's centre. Draws 6 normals and 2 uniforms at
// the mask frame, 4 uniforms at a pixel (none when the mask is empty: the identity rotation at
// the origin, then the centre's offset).
template <class P, class C, class G>
DualQuat<P> init_proposal(const ProposalConfig<P, C>& c, const MaskPixelOf<C> mask[], int i, G& g) {
  DualQuat<P> x = DualQuat<P>::identity();
  if (c.orientations > 0 && i % 2 == 1) {
    const Quat<P>& q = c.orientation[(i / 2) % c.orientations];
    x = geometry::perturb(geometry::from_rotation_translation(q, c.mask_point), g, proposal_translation_noise<P>(),
                          proposal_rotation_noise<P>());
  } else if (c.pixels > 0) {
    const int pick = static_cast<int>(static_cast<double>(g.uniform()) * static_cast<double>(c.pixels)) % c.pixels;
    const MaskPixelOf<C>& p = mask[pick];
    const C z = p.z + c.depth_offset;
    const Vec3<C> t{(numeric::from_int<C>(p.u) - c.camera.cx) / c.camera.fx * z, (numeric::from_int<C>(p.v) - c.camera.cy) / c.camera.fy * z, z};
    x = geometry::from_rotation_translation(geometry::random_quat<P>(g), geometry::cast<P>(t));
  }
  return geometry::from_rotation_translation(x.real, geometry::translation(x) - geometry::rotate(x.real, c.centre));
}

// The belief sampler's configuration of one stream t -> s at one iteration: the annealed jitter
// and reinit share (the host's schedule), and the joint for the neighbour's proposal.
template <class S>
struct BeliefSampleConfig {
  S sigma_t, sigma_r;   // the jitter of this iteration
  S reinit;             // the share of fresh proposals this iteration
  bool pairwise;        // the stream has a joint (t != s)
  bool s_is_parent;
  JointModel<S> joint;
};

// The draw for particle i: belief particle b of s with the jitter, or with probability `reinit`
// a fresh proposal: half the time (where the stream has a joint and a neighbour particle is
// given) a pose of s compatible with particle i of bel_t, jittered; else the initialisation's.
// Draws 1 uniform, then what the branch draws.
template <class S, class C, class G>
DualQuat<S> belief_sample(const BeliefSampleConfig<S>& c, const ProposalConfig<S, C>& proposal, const MaskPixelOf<C> mask[], int i,
                          const DualQuat<S>& b, bool has_neighbour, const DualQuat<S>& neighbour, G& g) {
  if (numeric::lit<S>(static_cast<double>(g.uniform())) < c.reinit) {
    if (has_neighbour && c.pairwise && g.uniform() < 0.5)
      return jitter(pairwise_sample(c.joint, neighbour, !c.s_is_parent, g), g, c.sigma_t, c.sigma_r);
    return init_proposal(proposal, mask, i, g);
  }
  return jitter(b, g, c.sigma_t, c.sigma_r);
}

}  // namespace nbp
}  // namespace mcpl
