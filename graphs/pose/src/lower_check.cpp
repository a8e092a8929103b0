// The lowered region against the CPU graph's description (describe.hpp): the region is written
// from the Problem, the graph is built from it too, and this keeps the two from drifting apart.
// Every stream lowers a channel of the graph, at that channel's depth and at its rate (tokens
// per call = tokens per iteration, unrolled and preloaded as the stream says); every
// channel of the graph is a stream, or one of the loops the region turns into iteration memory
// (into a belief sampler or a neighbour fetch), or leaves for the host (the estimates).
#include <map>
#include <sstream>

#include "mcpl/pose/lower.hpp"
#include "mcpl/runtime/describe.hpp"

namespace mcpl::pose {

std::vector<std::string> lowering_mismatches(const hw::Region& r, const Graph& g) {
  std::vector<std::string> out;
  const GraphRates rates = rates_of(g);
  if (!rates.consistent) out.push_back("the graph's rates are inconsistent: " + rates.problem);
  // Tokens each stream moves per call, from its producer's port.
  std::map<std::string, long> per_call;
  for (const hw::Process& q : r.processes)
    for (const hw::Port& port : q.ports)
      if (port.dir == hw::Port::Dir::out) per_call[port.name] = port.tokens;
  std::map<std::string, const hw::Stream*> lowered;  // by the CPU port it lowers
  for (const hw::Stream& s : r.streams) {
    lowered[s.origin] = &s;
    const ChannelBase* c = nullptr;
    for (const auto& ch : g.channels())
      if (ch->out_port().full_name() == s.origin) c = ch.get();
    if (!c) {
      out.push_back("stream '" + s.name + "' lowers '" + s.origin + "', which is no channel of the graph");
      continue;
    }
    if (static_cast<std::size_t>(s.depth) != c->depth())
      out.push_back("stream '" + s.name + "' has depth " + std::to_string(s.depth) + ", the graph's channel '" + c->name() + "' " + std::to_string(c->depth()));
    const Rate t = rates.tokens[static_cast<std::size_t>(c->index())];
    const long calls = per_call.count(s.name) ? per_call[s.name] : -1;
    if (!t.declared()) {
      out.push_back("channel '" + c->name() + "' declares no rate");
      continue;
    }
    // A share of a round-robin stream that the particles do not divide evenly (16 particles on
    // 3 cores: 16/3 per iteration) is the floor or the ceiling in each call: the region's
    // distribute starts its round at every call, the CPU's runs on across iterations.
    const Rate want = t * Rate(s.unrolled);
    const long lo = static_cast<long>(want.num / want.den), hi = lo + (want.den == 1 ? 0 : 1);
    if (calls < lo + s.preload || calls > hi + s.preload)
      out.push_back("stream '" + s.name + "' moves " + std::to_string(calls) + " tokens per call, the graph's channel '" + c->name() + "' " + t.str() +
                    " per iteration (x " + std::to_string(s.unrolled) + " unrolled + " + std::to_string(s.preload) + " preloaded)");
  }
  for (const auto& ch : g.channels()) {
    if (lowered.count(ch->out_port().full_name())) continue;
    const std::string kind = ch->consumer().kind();
    if (kind == "belief_sampler" || kind == "neighbour_fetch" || kind == "estimates") continue;  // iteration memory, the host
    out.push_back("channel '" + ch->name() + "' of the graph is not in the region");
  }
  return out;
}

}  // namespace mcpl::pose
