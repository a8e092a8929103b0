#pragma once
// The tokens and configurations of the lowered NBP region (region.hpp): plain data, the same
// layout on the CPU that records a run and in the testbench that replays it.
// C++14, as the HLS front end reads it.
#include <stdint.h>

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/nbp/pairwise.hpp"
#include "mcpl/raster/formats.hpp"
#include "mcpl/raster/raster_core_kernel.hpp"
#include "mcpl/raster/unary.hpp"

namespace mcpl {
namespace pose {
namespace hls_region {

using geometry::DualQuat;

// A triangle of a mesh: three vertex indices (the layout of the CPU's std::array<uint32_t, 3>).
struct Triangle {
  uint32_t v[3];
  const uint32_t& operator[](int i) const { return v[i]; }
};

// ---- Tokens ---------------------------------------------------------------------------------

template <class S>
struct ParticleTok {  // a particle of a message stream, by its slot
  int index;
  DualQuat<S> pose;
};
template <class S>
struct UnaryTok {  // a raster core's unary likelihood of a particle
  int index;
  S phi;
};
template <class S>
struct WeightTok {  // the weight merger's w_ts, with the belief unary riding along
  int index;
  S w;
  S phi_s;
};
template <class S>
struct FetchTok {  // neighbour fetch -> pairwise core: a message slot (pose, w), then the jobs (pose = mu_ts)
  DualQuat<S> pose;
  S w;
};
template <class S>
struct MessageSlot {  // a message as the message memory keeps it, one slot
  DualQuat<S> particle;
  S w;
  S phi_s;
};
template <class S>
struct Estimate {  // a node's estimate: the particle of largest combined weight
  DualQuat<S> pose;
};

// ---- Configurations (the host's, per call) ----------------------------------------------------

template <class S>
struct UnaryConfig {  // one unary unit: its part's raster core and likelihood
  raster::RasterCoreConfig<raster::UniformFormats<S> > raster;
  raster::UnaryParamsOf<S> params;
  bool has_segmentation;  // the frame has a segmentation of the part
};

template <class S>
struct PairwiseConfig {  // one stream's pairwise-potential cores
  nbp::JointModel<S> joint;
  bool s_is_parent;
  S rotation_weight, beta;
};

}  // namespace hls_region
}  // namespace pose
}  // namespace mcpl
