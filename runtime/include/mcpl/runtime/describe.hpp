#pragma once
// A graph as data, without running it: its processes (name, kind, cluster), channels (ends,
// token type, depth) and replicated stages, as JSON (`mcpl graph --json`, schema
// mcpl.graph/1), and as a Profile with no run in it, which Profile::to_dot draws.
#include <string>

#include "mcpl/runtime/graph.hpp"
#include "mcpl/runtime/profile.hpp"

namespace mcpl {

std::string describe_json(const Graph& g);
Profile structure_of(const Graph& g);

}  // namespace mcpl
