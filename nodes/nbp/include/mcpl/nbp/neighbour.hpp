#pragma once
// Datastream2 of the first paper's Fig. 2: for an outgoing particle mu_ts, the neighbour weight
//   w_neigh = prod over u in rho(t) \ s of  sum_j w_ut^(j) psi(mu_ts, mu_ut^(j))     (Algorithm 1)
// computed by P pairwise-potential cores, each over a partition of the M incoming particles,
// then an adder tree.
//
// The number of cores must change the speed, never the result: a sum in floating point depends
// on its order. So the cores write their terms into the M slots of the message memory, and the
// adder tree sums the M slots in one fixed pairwise order — the same whatever the partition.
#include <cstddef>
#include <span>

#include "mcpl/nbp/pairwise.hpp"

namespace mcpl::nbp {

// Core `core` of `cores`: its contiguous share of [0, m).
struct Partition {
  std::size_t begin, end;
};
inline Partition partition(std::size_t m, std::size_t core, std::size_t cores) {
  const std::size_t base = m / cores, extra = m % cores;
  const std::size_t begin = core * base + (core < extra ? core : extra);
  return {begin, begin + base + (core < extra ? 1 : 0)};
}

// One pairwise-potential core: terms[j] = w[j] * psi(x_s, x_t[j]) for j in its partition.
// `s_is_parent`: the joint runs from s to t (psi takes the parent's pose first).
template <class S>
void pairwise_core(const JointModel<S>& j, bool s_is_parent, const DualQuat<S>& x_s, std::span<const DualQuat<S>> x_t, std::span<const S> w,
                   Partition part, S rotation_weight, S beta, std::span<S> terms) {
  for (std::size_t k = part.begin; k < part.end; ++k) {
    const S psi = s_is_parent ? pairwise_potential(j, x_s, x_t[k], rotation_weight, beta)
                              : pairwise_potential(j, x_t[k], x_s, rotation_weight, beta);
    terms[k] = w[k] * psi;
  }
}

// The adder tree: a fixed pairwise reduction of the slots (halves split at n / 2, recursively),
// so the result depends on the values only, not on who wrote them.
template <class S>
S adder_tree(std::span<const S> v) {
  if (v.empty()) return S(0);
  if (v.size() == 1) return v[0];
  const std::size_t half = v.size() / 2;
  return adder_tree(v.subspan(0, half)) + adder_tree(v.subspan(half));
}

}  // namespace mcpl::nbp
