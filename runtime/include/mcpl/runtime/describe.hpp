#pragma once
// A graph as data, without running it: its processes (name, kind, cluster), channels (ends,
// token type, depth) and replicated stages, as JSON (`mcpl graph --json`, schema
// mcpl.graph/1), and as a Profile with no run in it, which Profile::to_dot draws.
#include <string>
#include <vector>

#include "mcpl/runtime/graph.hpp"
#include "mcpl/runtime/profile.hpp"

namespace mcpl {

// The graph's balance equations solved from its ports' declared rates: for every channel whose
// two ends declare a rate, firings(producer) * rate(out) == firings(consumer) * rate(in). In
// each connected part the least-firing process (not counting replicas, whose firings are shares
// of their stage's) fires once per iteration. A channel or process
// the declared rates do not reach has rate 0 (unknown); rates that contradict each other make
// the graph inconsistent, and `problem` names the channel.
struct GraphRates {
  bool consistent = true;
  std::string problem;
  std::vector<Rate> firings;  // per process, by index in Graph::processes()
  std::vector<Rate> tokens;   // per channel, by index in Graph::channels(): tokens per iteration
};
GraphRates rates_of(const Graph& g);

std::string describe_json(const Graph& g);
Profile structure_of(const Graph& g);

}  // namespace mcpl
