#pragma once
// The tokens and configurations of the lowered NBP region (region.hpp): plain data, the same
// layout on the CPU that records a run and in the testbench that replays it.
// C++14, as the HLS front end reads it.
#include <stdint.h>

#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/nbp/pairwise.hpp"
#include "mcpl/nbp/proposal.hpp"
#include "mcpl/pose/numbers.hpp"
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

// Tokens and configurations take the design's number bundle N (numbers.hpp).
template <class N>
struct ParticleTok {  // a particle of a message stream, by its slot
  int index;
  DualQuat<typename N::pose> pose;
};
template <class N>
struct UnaryTok {  // a raster core's unary likelihood of a particle
  int index;
  typename N::weight phi;
};
template <class N>
struct WeightTok {  // the weight merger's w_ts, with the belief unary riding along
  int index;
  typename N::weight w;
  typename N::weight phi_s;
};
template <class N>
struct FetchTok {  // neighbour fetch -> pairwise core: a message slot (pose, w), then the jobs (pose = mu_ts)
  DualQuat<typename N::pose> pose;
  typename N::weight w;
};
template <class N>
struct MessageSlot {  // a message as the message memory keeps it, one slot
  DualQuat<typename N::pose> particle;
  typename N::weight w;
  typename N::weight phi_s;
};
template <class N>
struct Estimate {  // a node's estimate: the particle of largest combined weight
  DualQuat<typename N::pose> pose;
};

// ---- Configurations (the host's, per call) ----------------------------------------------------

template <class N>
struct UnaryConfig {  // one unary unit: its part's raster core and likelihood
  raster::RasterCoreConfig<typename N::raster> raster;
  raster::UnaryParamsOf<typename N::weight> params;
  bool has_segmentation;  // the frame has a segmentation of the part
};

template <class N>
struct PairwiseConfig {  // one stream's pairwise-potential cores
  nbp::JointModel<typename N::pose> joint;
  bool s_is_parent;
  typename N::pose rotation_weight;
  typename N::weight beta;
};

template <class N>
struct SamplerConfig {  // typedefs of the belief sampler's configurations in N
  typedef nbp::BeliefSampleConfig<typename N::pose> sample;
  typedef nbp::ProposalConfig<typename N::pose, typename N::camera> proposal;
  typedef nbp::MaskPixelOf<typename N::camera> mask_pixel;
};

// ---- Conversions between formats: assign(out, in), field by field through numeric::convert
// (the host's double configuration into the design's formats; a recording in double into the
// testbench's formats and back, exact both ways for formats of 53 bits or fewer). ------------

template <class T, class S>
inline void assign(T& o, const S& i) {
  o = numeric::convert<T>(i);
}
inline void assign(Triangle& o, const Triangle& i) { o = i; }
template <class T, class S>
inline void assign(geometry::Vec3<T>& o, const geometry::Vec3<S>& i) {
  o = geometry::cast<T>(i);
}
template <class T, class S>
inline void assign(geometry::Quat<T>& o, const geometry::Quat<S>& i) {
  o = geometry::cast<T>(i);
}
template <class T, class S>
inline void assign(DualQuat<T>& o, const DualQuat<S>& i) {
  o = geometry::cast<T>(i);
}
template <class T, class S>
inline void assign(raster::Vertex3<T>& o, const raster::Vertex3<S>& i) {
  assign(o.x, i.x);
  assign(o.y, i.y);
  assign(o.z, i.z);
}
template <class T, class S>
inline void assign(raster::Intrinsics<T>& o, const raster::Intrinsics<S>& i) {
  assign(o.fx, i.fx);
  assign(o.fy, i.fy);
  assign(o.cx, i.cx);
  assign(o.cy, i.cy);
}
template <class T, class S>
inline void assign(nbp::JointModel<T>& o, const nbp::JointModel<S>& i) {
  o = nbp::cast<T>(i);
}
template <class T, class S>
inline void assign(nbp::MaskPixelOf<T>& o, const nbp::MaskPixelOf<S>& i) {
  o.u = i.u;
  o.v = i.v;
  assign(o.z, i.z);
}
template <class P, class C, class Q, class D>
inline void assign(nbp::ProposalConfig<P, C>& o, const nbp::ProposalConfig<Q, D>& i) {
  assign(o.camera, i.camera);
  o.pixels = i.pixels;
  assign(o.depth_offset, i.depth_offset);
  assign(o.centre, i.centre);
  o.orientations = i.orientations;
  for (int k = 0; k < 4; ++k) assign(o.orientation[k], i.orientation[k]);
  assign(o.mask_point, i.mask_point);
}
template <class T, class S>
inline void assign(nbp::BeliefSampleConfig<T>& o, const nbp::BeliefSampleConfig<S>& i) {
  assign(o.sigma_t, i.sigma_t);
  assign(o.sigma_r, i.sigma_r);
  assign(o.reinit, i.reinit);
  o.pairwise = i.pairwise;
  o.s_is_parent = i.s_is_parent;
  assign(o.joint, i.joint);
}
template <class A, class B>
inline void assign(MessageSlot<A>& o, const MessageSlot<B>& i) {
  assign(o.particle, i.particle);
  assign(o.w, i.w);
  assign(o.phi_s, i.phi_s);
}
template <class A, class B>
inline void assign(Estimate<A>& o, const Estimate<B>& i) {
  assign(o.pose, i.pose);
}
template <class F, class G>
inline void assign(raster::RasterCoreConfig<F>& o, const raster::RasterCoreConfig<G>& i) {
  assign(o.camera, i.camera);
  o.image_width = i.image_width;
  o.image_height = i.image_height;
  o.window = i.window;
  o.vertices = i.vertices;
  o.triangles = i.triangles;
  assign(o.centre, i.centre);
  o.label = i.label;
  o.has_labels = i.has_labels;
  assign(o.threshold, i.threshold);
  assign(o.near, i.near);
  o.faces = i.faces;
}
template <class A, class B>
inline void assign(UnaryConfig<A>& o, const UnaryConfig<B>& i) {
  assign(o.raster, i.raster);
  o.params = raster::convert_params<typename A::weight>(i.params);
  o.has_segmentation = i.has_segmentation;
}
template <class A, class B>
inline void assign(PairwiseConfig<A>& o, const PairwiseConfig<B>& i) {
  assign(o.joint, i.joint);
  o.s_is_parent = i.s_is_parent;
  assign(o.rotation_weight, i.rotation_weight);
  assign(o.beta, i.beta);
}
// The value in another format.
template <class T, class S>
inline T converted(const S& i) {
  T o;
  assign(o, i);
  return o;
}

}  // namespace hls_region
}  // namespace pose
}  // namespace mcpl
