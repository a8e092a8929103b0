#pragma once
// Datastream2 of the first paper's Fig. 2: for an outgoing particle mu_ts, the neighbour weight
//   w_neigh = prod over u in rho(t) \ s of  sum_j w_ut^(j) psi(mu_ts, mu_ut^(j))     (Algorithm 1)
// computed by P pairwise-potential cores, each over a partition of the M incoming particles,
// then an adder tree.
//
// The number of cores must change the speed, never the result: a sum in floating point depends
// on its order. So the cores write their terms into the M slots of the message memory, and the
// adder tree sums the M slots in one fixed pairwise order — the same whatever the partition.
//
// Kernels: C++14, no allocation, no recursion; MaxM bounds the particles of a message.
#include <stdint.h>

#include "mcpl/nbp/pairwise.hpp"

namespace mcpl {
namespace nbp {

// Core `core` of `cores`: its contiguous share of [0, m).
struct Partition {
  int begin, end;
};
inline Partition partition(int m, int core, int cores) {
  const int base = m / cores, extra = m % cores;
  const int begin = core * base + (core < extra ? core : extra);
  Partition p;
  p.begin = begin;
  p.end = begin + base + (core < extra ? 1 : 0);
  return p;
}

// One pairwise-potential core: terms[j] = w[j] * psi(x_s, x_t[j]) for j in its partition
// (x_t, w and terms hold the message's M slots). `s_is_parent`: the joint runs from s to t
// (psi takes the parent's pose first).
// Poses in P, weights and terms in Wt (the same type for a single-format build).
template <int MaxM, class P, class Wt>
void pairwise_core(const JointModel<P>& j, bool s_is_parent, const DualQuat<P>& x_s, const DualQuat<P> x_t[], const Wt w[], Partition part,
                   P rotation_weight, Wt beta, Wt terms[]) {
  const JointFrame<P> f = joint_frame(j);
  // m = origin^-1 x_parent^-1 x_child, associated as pairwise_potential does: with s the parent
  // the left factor is the same for every pair.
  const DualQuat<P> left_s = f.origin_inverse * geometry::inverse(x_s);
  for (int i = 0; i < MaxM; ++i) {
    const int k = part.begin + i;
    if (k >= part.end) break;
    const DualQuat<P> m = s_is_parent ? left_s * x_t[k] : (f.origin_inverse * geometry::inverse(x_t[k])) * x_s;
    terms[k] = w[k] * joint_potential<Wt, P>(j, f, m, rotation_weight, beta);
  }
}

// The adder tree over slots[0, n): level by level, slot i takes slot i + stride (stride 1, 2,
// 4, ...), as a hardware tree of adders over the next power of two with the missing inputs
// zero. The order depends on n alone, not on who wrote the slots. Sums in place: the slots
// are scratch afterwards. An empty set sums to zero.
template <int MaxM, class S>
S adder_tree(S slots[], int n) {
  if (n <= 0) return numeric::zero<S>();
  for (int stride = 1; stride < MaxM; stride *= 2) {
    if (stride >= n) break;
    for (int i = 0; i < MaxM; i += 2 * stride) {
      if (i + stride >= n) break;
      slots[i] = slots[i] + slots[i + stride];
    }
  }
  return slots[0];
}

}  // namespace nbp
}  // namespace mcpl
