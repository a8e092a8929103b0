#pragma once
// The processes of one NBP iteration as an HLS dataflow region (the first paper's Figs. 2-5):
// each a function over hls::stream ports and memories that calls the kernels of nodes/*/kernels,
// the same kernels the CPU's processes call, in the same order, so a C simulation of the
// lowered design gives the CPU run's numbers bit for bit.
//
// `mcpl lower` (graphs/pose/src/lower*.cpp) writes one function per process instance that calls
// these with the instance's static sizes; the routing processes whose port count varies with
// the design (distribute, collect, neighbour fetch, adder tree, resampler's gather) it writes
// itself, as loops over these tokens.
//
// The iteration memory (the beliefs, the previous messages, the estimates) is outside the
// region: arrays the host passes in and swaps between calls (ping-pong), not feedback streams.
//
// C++14, no allocation, no exceptions, loops bounded by the template sizes.
#include <stdint.h>

#include "hls_stream.h"
#include "mcpl/geometry/dual_quat.hpp"
#include "mcpl/nbp/belief.hpp"
#include "mcpl/nbp/neighbour.hpp"
#include "mcpl/nbp/proposal.hpp"
#include "mcpl/nbp/sampling.hpp"
#include "mcpl/pose/draws.hpp"
#include "mcpl/pose/region_types.hpp"
#include "mcpl/pose/steps.hpp"
#include "mcpl/raster/formats.hpp"
#include "mcpl/raster/raster_core_kernel.hpp"
#include "mcpl/raster/segmentation.hpp"
#include "mcpl/raster/unary.hpp"

namespace mcpl {
namespace pose {
namespace hls_region {


// An optional port a stream does not have (a filter's stream has no Datastream1 or 2): writes
// vanish, reads give what an absent input means (a weight of one).
struct Absent {};
template <class T>
inline void put(hls::stream<T>& s, const T& t) {
  s.write(t);
}
template <class T>
inline void put(Absent&, const T&) {}
template <class N>
inline typename N::weight phi_of(hls::stream<UnaryTok<N> >& s) {
  return s.read().phi;
}
template <class N>
inline typename N::weight weight_of(hls::stream<typename N::weight>& s) {
  return s.read();
}
struct AbsentWeight {};
template <class N>
inline typename N::weight phi_of(AbsentWeight&) {
  return numeric::one<typename N::weight>();
}
template <class N>
inline typename N::weight weight_of(AbsentWeight&) {
  return numeric::one<typename N::weight>();
}

// ---- Processes --------------------------------------------------------------------------------

// The belief sampler of stream `stream` (t -> s): mu_ts from bel_s (jitter or fresh proposal,
// with bel_t for the neighbour's proposal), down Datastreams 0-2 and to the message memory.
template <class N, int M, bool Pairwise, class Ds1, class Ds2>
void belief_sampler(uint64_t seed, int stream, int iteration, const typename SamplerConfig<N>::sample& cfg,
                    const typename SamplerConfig<N>::proposal& proposal, const typename SamplerConfig<N>::mask_pixel mask[],
                    const DualQuat<typename N::pose> bel_s[M], const DualQuat<typename N::pose> bel_t[M], hls::stream<ParticleTok<N> >& ds0, Ds1& ds1,
                    Ds2& ds2, hls::stream<ParticleTok<N> >& mu) {
  for (int i = 0; i < M; ++i) {
    Rng g = particle_rng(seed, Draw::belief_sampler, static_cast<uint64_t>(stream), iteration, static_cast<uint64_t>(i));
    const DualQuat<typename N::pose> b = bel_s[i];
    const DualQuat<typename N::pose> n = Pairwise ? bel_t[i] : b;
    ParticleTok<N> t;
    t.index = i;
    t.pose = nbp::belief_sample(cfg, proposal, mask, i, b, Pairwise, n, g);
    ds0.write(t);
    put(ds1, t);
    put(ds2, t);
    mu.write(t);
  }
}

// Datastream1's pairwise sampler: a pose of t compatible with mu_ts under the joint.
template <class N, int M>
void pairwise_sampler(uint64_t seed, int stream, int iteration, const nbp::JointModel<typename N::pose>& joint, bool s_is_parent,
                      hls::stream<ParticleTok<N> >& in, hls::stream<ParticleTok<N> >& out) {
  for (int k = 0; k < M; ++k) {
    ParticleTok<N> t = in.read();
    Rng g = particle_rng(seed, Draw::pairwise_sampler, static_cast<uint64_t>(stream), iteration, static_cast<uint64_t>(t.index));
    t.pose = nbp::pairwise_sample(joint, t.pose, s_is_parent, g);
    out.write(t);
  }
}

// One raster core of a unary unit: `tokens` particles in, their unary likelihoods out, in order.
// mem: the core's own raster-core memory (W x W) and mesh scratch.
template <class N, int W, int MaxV, int MaxT, class Tri>
void unary_core(int tokens, const UnaryConfig<N>& cfg, const raster::Vertex3<typename N::raster::coord> vertices[MaxV], const Tri triangles[MaxT],
                const typename N::raster::depth depth[], const uint16_t labels[], const uint32_t segmentation[], hls::stream<ParticleTok<N> >& in,
                hls::stream<UnaryTok<N> >& out, raster::RasterCoreMemory<typename N::raster, W, MaxV, MaxT>& mem) {
  for (int k = 0; k < tokens; ++k) {
    const ParticleTok<N> p = in.read();
    UnaryTok<N> u;
    u.index = p.index;
    u.phi = unary_of<N, W, MaxV, MaxT>(cfg, p.pose, vertices, triangles, depth, labels, segmentation, mem.depth, mem.flags, mem.stamp, mem.generation,
                                       mem.posed, mem.camera, mem.todo);
    out.write(u);
  }
}

// One pairwise-potential core of a stream with K neighbour messages: loads its partition of
// each message, then for each of the M jobs writes w_ut^(j) psi(mu_ts, mu_ut^(j)) over its
// partition, message after message.
template <class N, int M, int K, int Core, int Cores>
void pairwise_core(const PairwiseConfig<N>& cfg, hls::stream<FetchTok<N> >& in, hls::stream<typename N::weight>& out) {
  typedef typename N::weight Wt;
  // Locals, not statics: two instances of one template (two streams' cores) run at once in the
  // concurrent simulation, and each is its own memory on the FPGA.
  DualQuat<typename N::pose> particles[K][M];
  Wt weights[K][M];
  Wt slots[M];
  const nbp::Partition part = nbp::partition(M, Core, Cores);
  for (int u = 0; u < K; ++u)
    for (int j = 0; j < M; ++j) {
      if (j < part.begin) continue;
      if (j >= part.end) break;
      const FetchTok<N> t = in.read();
      particles[u][j] = t.pose;
      weights[u][j] = t.w;
    }
  for (int i = 0; i < M; ++i) {
    const FetchTok<N> job = in.read();
    for (int u = 0; u < K; ++u) {
      nbp::pairwise_core<M>(cfg.joint, cfg.s_is_parent, job.pose, particles[u], weights[u], part, cfg.rotation_weight, cfg.beta, slots);
      for (int j = 0; j < M; ++j) {
        if (j < part.begin) continue;
        if (j >= part.end) break;
        out.write(slots[j]);
      }
    }
  }
}

// The weight merger: w_ts = w_unary * w_neigh (one where the stream lacks the datastream).
template <class N, int M, class MessageUnary, class Neighbour>
void weight_merger(hls::stream<UnaryTok<N> >& belief_unary, MessageUnary& message_unary, Neighbour& neighbour, hls::stream<WeightTok<N> >& out) {
  for (int i = 0; i < M; ++i) {
    const UnaryTok<N> b = belief_unary.read();
    const typename N::weight w_unary = phi_of<N>(message_unary);
    const typename N::weight w_neigh = weight_of<N>(neighbour);
    WeightTok<N> w;
    w.index = b.index;
    w.w = nbp::merge_weights(w_unary, w_neigh);
    w.phi_s = b.phi;
    out.write(w);
  }
}

// The message memory: m_ts assembled by slot and normalised, written to the iteration memory
// (for the next call's neighbour fetches) and streamed to the node's resampler.
template <class N, int M>
void message_memory(hls::stream<ParticleTok<N> >& mu, hls::stream<WeightTok<N> >& weight, MessageSlot<N> message_out[M],
                    hls::stream<MessageSlot<N> >& to_resampler) {
  DualQuat<typename N::pose> particles[M];
  typename N::weight w[M], phi[M];
  for (int i = 0; i < M; ++i) {
    const ParticleTok<N> x = mu.read();
    const WeightTok<N> y = weight.read();
    particles[x.index] = x.pose;
    w[y.index] = y.w;
    phi[y.index] = y.phi_s;
  }
  nbp::normalise_weights<M>(w, M);
  for (int i = 0; i < M; ++i) {
    MessageSlot<N> s;
    s.particle = particles[i];
    s.w = w[i];
    s.phi_s = phi[i];
    message_out[i] = s;
    to_resampler.write(s);
  }
}

// The belief update of a node from its K incoming messages (K * M slots, message after
// message): Algorithm 2's resampling, and the estimate. When no particle carries weight the
// belief and the estimate stay what they were.
template <class N, int M, int K>
void resample_node(uint64_t seed, int node, int iteration, const MessageSlot<N> slots[K * M], const DualQuat<typename N::pose> belief_in[M],
                   const Estimate<N>& estimate_in, DualQuat<typename N::pose> belief_out[M], Estimate<N>& estimate_out) {
  typedef typename N::weight Wt;
  DualQuat<typename N::pose> particles[K * M];
  Wt weights[K * M], unary[K * M], combined[K * M];
  int picks[M];
  DualQuat<typename N::pose> next[M];
  for (int k = 0; k < K * M; ++k) {
    particles[k] = slots[k].particle;
    weights[k] = slots[k].w;
    unary[k] = slots[k].phi_s;
  }
  Rng g = particle_rng(seed, Draw::resampler, static_cast<uint64_t>(node), iteration, 0);
  if (nbp::belief_update<K, M>(K, M, particles, weights, unary, g, combined, picks, next)) {
    const int best = nbp::estimate_slot<K * M>(combined, K * M);
    estimate_out.pose = particles[best];
    for (int i = 0; i < M; ++i) belief_out[i] = next[i];
  } else {
    estimate_out = estimate_in;
    for (int i = 0; i < M; ++i) belief_out[i] = belief_in[i];
  }
}

}  // namespace hls_region
}  // namespace pose
}  // namespace mcpl
