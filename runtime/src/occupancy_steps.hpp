#pragma once
// The channels' occupancy over a run as step functions, from a trace's counter samples: what
// the profile analysis (analysis.cpp) and the occupancy picture (occupancy_svg.cpp) both read.
#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mcpl/runtime/analysis.hpp"

namespace mcpl::detail {

// The occupancy of each channel as a step function, from the trace's samples.
struct Step {
  std::uint64_t at;
  std::uint32_t v;
};
inline std::vector<std::vector<Step>> channel_steps(const Profile& prof, const Trace& t) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < prof.channels.size(); ++i) index[prof.channels[i].name] = i;
  std::vector<int> to_profile(t.channel_names.size(), -1);
  for (std::size_t i = 0; i < t.channel_names.size(); ++i) {
    auto it = index.find(t.channel_names[i]);
    if (it != index.end()) to_profile[i] = static_cast<int>(it->second);
  }
  std::vector<std::vector<Step>> s(prof.channels.size());
  for (const auto& c : t.counters) {
    if (c.channel < 0 || static_cast<std::size_t>(c.channel) >= to_profile.size()) continue;
    const int p = to_profile[static_cast<std::size_t>(c.channel)];
    if (p < 0) continue;
    auto& v = s[static_cast<std::size_t>(p)];
    if (!v.empty() && v.back().at > c.at_ns) continue;  // counters are sorted; be safe
    v.push_back({c.at_ns, c.occupancy});
  }
  return s;
}
// The span the step functions cover: the run, or up to the last sample of a truncated trace.
inline double trace_end_ns(const Profile& prof, const Trace& t) {
  if (!t.truncated) return prof.wall_ns;
  std::uint64_t last = 0;
  for (const auto& c : t.counters) last = std::max(last, c.at_ns);
  for (const auto& s : t.slices) last = std::max(last, s.end_ns);
  return static_cast<double>(last);
}
}  // namespace mcpl::detail
