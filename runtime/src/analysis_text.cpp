// The profile report as text: the table a person reads after `mcpl profile`.
#include "mcpl/runtime/analysis.hpp"

#include "format.hpp"

#include <iomanip>
#include <sstream>

namespace mcpl {

using detail::ms;
using detail::pct;

std::string ProfileReport::to_text() const {
  std::ostringstream o;
  o << "profile report: graph '" << graph << "' on " << executor << " (" << threads << (threads == 1 ? " thread" : " threads")
    << "), wall " << ms(wall_ns) << " ms\n";
  o << "work " << ms(work_ns) << " ms in all: the threads were busy " << pct(cpu_utilisation) << " of the run"
    << (bottleneck.cpu_bound ? " (CPU-bound: every process's speed-up shortens the run by about its work / threads)" : "") << "\n";
  if (process_cpu_ns && *process_cpu_ns < 0.8 * work_ns)
    o << "note: the machine was busy: the run got " << ms(*process_cpu_ns) << " ms of CPU time for " << ms(work_ns)
      << " ms of work;\n      other programs took the cores, so every work share includes time its thread was preempted\n";
  if (trace_truncated) o << "note: the trace was truncated; its occupancy figures cover only its first part\n";
  o << "\n";
  const Bottleneck& b = bottleneck;
  if (!b.found) {
    o << "BOTTLENECK: none (no processes)\n";
  } else {
    o << "BOTTLENECK: " << (b.replicas > 1 ? "stage '" : "process '") << b.unit << "' (" << b.kind
      << (b.replicas > 1 ? ", " + std::to_string(b.replicas) + " replicas" : std::string()) << "): load" << pct(b.load) << "; "
      << (b.replicas > 1 ? "per replica " : "") << "work" << pct(b.work_share) << ", wait-in" << pct(b.wait_in_share) << ", wait-out"
      << pct(b.wait_out_share) << ", ready" << pct(b.ready_share) << "\n";
    o << "  before it, producers blocked on output behind it (FULL channels):";
    if (b.upstream.empty()) o << " none";
    o << "\n";
    for (const auto& l : b.upstream)
      o << "    " << std::string(static_cast<std::size_t>(2 * (l.hop - 1)), ' ') << "[" << l.hop << "] '" << l.channel << "'  full"
        << pct(l.share) << "\n";
    o << "  after it, consumers starved (EMPTY channels):";
    if (b.downstream.empty()) o << " none";
    o << "\n";
    for (const auto& l : b.downstream)
      o << "    " << std::string(static_cast<std::size_t>(2 * (l.hop - 1)), ' ') << "[" << l.hop << "] '" << l.channel << "'  empty"
        << pct(l.share) << "\n";
    if (!b.runner_up.empty()) {
      char line[160];
      std::snprintf(line, sizeof line, "%.2fx", b.runner_up_load > 0 ? b.load / b.runner_up_load : 0.0);
      o << "  next: '" << b.runner_up << "' with load" << pct(b.runner_up_load);
      if (!b.cpu_bound) o << ": a speed-up of the bottleneck beyond " << line << " makes it the limit";
      o << "\n";
    }
    if (b.cpu_bound && !b.dominant_kind.empty())
      o << "  CPU-bound: the time goes where the work is: kind '" << b.dominant_kind << "' did" << pct(b.dominant_kind_work_fraction)
        << " of it; every " << b.dominant_kind << " twice as fast would shorten the run by about"
        << pct(b.dominant_kind_work_fraction / 2) << "\n";
    if (b.load < 0.5 && b.upstream.empty() && b.downstream.empty()) {
      if (b.cpu_bound)
        o << "  (a weak verdict: no unit is busy for half the run and no channel stalls, but the threads are saturated:\n"
             "   the run is CPU-bound and shortens by about the work a speed-up saves / threads; see the work by kind)\n";
      else
        o << "  (a weak verdict: no unit is busy for half the run and no channel stalls: the run is latency-bound,\n"
             "   its processes wait on each other in turn)\n";
    }
  }
  o << "  " << claim.statement << "\n\n";

  std::size_t w = 4;
  for (const auto& u : units) w = std::max(w, u.name.size());
  std::size_t kw = 4;
  for (const auto& k : kinds) kw = std::max(kw, k.kind.size());
  o << "units (replicated stages as one, per-replica means), by load:\n";
  o << std::left << std::setw(static_cast<int>(w)) << "unit" << "  " << std::setw(static_cast<int>(kw)) << "kind"
    << "    k    load    work  wait-in wait-out   ready\n";
  for (const auto& u : units)
    o << std::left << std::setw(static_cast<int>(w)) << u.name << "  " << std::setw(static_cast<int>(kw)) << u.kind << std::right
      << std::setw(5) << u.replicas << " " << pct(u.load) << "  " << pct(u.work_share) << "  " << pct(u.wait_in_share) << "  "
      << pct(u.wait_out_share) << "  " << pct(u.ready_share) << (u.candidate ? "" : "  (blocked on output)") << "\n";

  o << "\nwork by kind:\n" << std::left << std::setw(static_cast<int>(kw)) << "kind" << "  processes     work-ms  of-all-work\n";
  for (const auto& k : kinds) {
    char line[96];
    std::snprintf(line, sizeof line, "  %9zu %11s       %s", k.processes, ms(k.work_ns).c_str(), pct(k.work_fraction).c_str());
    o << std::left << std::setw(static_cast<int>(kw)) << k.kind << line << "\n";
  }

  std::size_t pw = 7;
  for (const auto& p : processes) pw = std::max(pw, p.name.size());
  o << "\nprocesses:\n" << std::left << std::setw(static_cast<int>(pw)) << "process" << "    work  wait-in wait-out   ready\n";
  for (const auto& p : processes)
    o << std::left << std::setw(static_cast<int>(pw)) << p.name << "  " << pct(p.work_share) << "  " << pct(p.wait_in_share) << "  "
      << pct(p.wait_out_share) << "  " << pct(p.ready_share) << "\n";

  std::size_t cw = 7;
  for (const auto& c : channels) cw = std::max(cw, c.name.size());
  o << "\nchannels (full/empty: share of the run its producer/consumer was parked on it; stall in ms):\n" << std::left
    << std::setw(static_cast<int>(cw)) << "channel" << " depth    tokens   max  mean-occ   fill    full   empty prod-stall cons-stall"
    << (trace_used ? "  at-depth no-token" : "") << "  state\n";
  for (const auto& c : channels) {
    char line[256];
    std::snprintf(line, sizeof line, " %5zu %9llu %5zu %9.2f %s %s %s %10s %10s", c.depth, static_cast<unsigned long long>(c.tokens),
                  c.high_water, c.mean_occupancy, pct(c.mean_fill).c_str(), pct(c.full_share).c_str(), pct(c.empty_share).c_str(),
                  ms(c.producer_stall_ns).c_str(), ms(c.consumer_stall_ns).c_str());
    o << std::left << std::setw(static_cast<int>(cw)) << c.name << line;
    if (trace_used)
      o << "    " << (c.time_at_depth_share ? pct(*c.time_at_depth_share) : std::string("     -")) << "   "
        << (c.time_empty_share ? pct(*c.time_empty_share) : std::string("     -"));
    o << "  " << (c.state.empty() ? "-" : c.state == "full" ? "FULL" : "EMPTY") << "\n";
  }
  return o.str();
}

}  // namespace mcpl
