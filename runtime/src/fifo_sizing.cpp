#include "mcpl/runtime/fifo_sizing.hpp"

#include <algorithm>
#include <iomanip>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace mcpl {

namespace {

using Kind = ServiceRecord::OpKind;

struct Event {
  std::uint64_t at;
  std::uint64_t seq;  // ties in insertion order: deterministic
  int process;
  bool operator>(const Event& o) const { return std::tie(at, seq) > std::tie(o.at, o.seq); }
};

}  // namespace

ReplayResult replay(const ServiceRecord& rec, const std::vector<std::size_t>& depths) { return replay(rec, depths, false); }

ReplayResult replay(const ServiceRecord& rec, const std::vector<std::size_t>& depths, bool critical_path) {
  if (rec.truncated) throw std::invalid_argument("replay: the service record is truncated (RunOptions::service_op_cap)");
  const std::size_t nc = rec.channels.size();
  const std::size_t np = rec.processes.size();
  if (depths.size() != nc) throw std::invalid_argument("replay: " + std::to_string(depths.size()) + " depths for " + std::to_string(nc) + " channels");
  if (rec.ops.size() != np || rec.tail_ns.size() != np) throw std::invalid_argument("replay: malformed service record");

  std::vector<std::size_t> occ(nc, 0);
  std::vector<char> closed(nc, 0);
  std::vector<int> blocked_writer(nc, -1), blocked_reader(nc, -1);
  std::vector<std::size_t> next(np, 0);    // index of the next operation
  std::vector<char> done(np, 0);
  std::vector<char> finishing(np, 0);      // doing the tail work
  std::vector<std::uint64_t> finish_at(np, 0);
  std::vector<int> waits_on(np, -1);
  std::vector<std::vector<int>> produces(np);
  for (std::size_t c = 0; c < nc; ++c) {
    const int p = rec.channels[c].producer;
    if (p < 0 || static_cast<std::size_t>(p) >= np) throw std::invalid_argument("replay: channel without a producer");
    produces[static_cast<std::size_t>(p)].push_back(static_cast<int>(c));
  }

  ReplayResult r;
  r.high_water.assign(nc, 0);
  r.full_ns.assign(nc, 0);
  r.empty_ns.assign(nc, 0);
  std::vector<std::uint64_t> blocked_since(np, 0);
  std::priority_queue<Event, std::vector<Event>, std::greater<>> q;
  std::uint64_t seq = 0;
  // Schedules p's next step: the work before its next operation (or its tail), from time t.
  auto schedule_next = [&](int p, std::uint64_t t) {
    const auto& ops = rec.ops[static_cast<std::size_t>(p)];
    const std::size_t k = next[static_cast<std::size_t>(p)];
    if (k < ops.size()) {
      q.push({t + ops[k].work_ns, seq++, p});
    } else {
      finishing[static_cast<std::size_t>(p)] = 1;
      q.push({t + rec.tail_ns[static_cast<std::size_t>(p)], seq++, p});
    }
  };
  // For the critical path: what let each operation (index ops.size(): the finish) complete.
  // Its own work (q < 0), or the operation j of process q that woke it.
  struct Cause {
    int q = -1;
    std::uint32_t j = 0;
  };
  std::vector<std::vector<Cause>> cause;
  std::vector<Cause> woken_by(np);
  std::vector<char> retrying(np, 0);
  if (critical_path)
    for (std::size_t p = 0; p < np; ++p) cause.emplace_back(rec.ops[p].size() + 1);
  // A blocked process retries its operation at t (its work is already done); `by` is the
  // process whose operation `by_op` woke it.
  auto wake = [&](int& slot, std::uint64_t t, int by, std::size_t by_op) {
    if (slot < 0) return;
    const auto w = static_cast<std::size_t>(slot);
    if (waits_on[w] >= 0) {  // the blocked stretch, on the channel it waited on
      const auto c = static_cast<std::size_t>(waits_on[w]);
      (rec.ops[w][next[w]].kind == Kind::write ? r.full_ns : r.empty_ns)[c] += t - blocked_since[w];
    }
    q.push({t, seq++, slot});
    waits_on[static_cast<std::size_t>(slot)] = -1;
    woken_by[static_cast<std::size_t>(slot)] = {by, static_cast<std::uint32_t>(by_op)};
    retrying[static_cast<std::size_t>(slot)] = 1;
    slot = -1;
  };
  for (std::size_t p = 0; p < np; ++p) schedule_next(static_cast<int>(p), 0);

  std::uint64_t now = 0;
  std::size_t live = np;
  while (!q.empty()) {
    const Event e = q.top();
    q.pop();
    now = e.at;
    const auto p = static_cast<std::size_t>(e.process);
    if (finishing[p]) {
      done[p] = 1;
      finish_at[p] = now;
      --live;
      r.makespan_ns = std::max(r.makespan_ns, now);
      for (int c : produces[p]) {
        closed[static_cast<std::size_t>(c)] = 1;
        wake(blocked_reader[static_cast<std::size_t>(c)], now, e.process, rec.ops[p].size());
      }
      continue;
    }
    const ServiceRecord::Op& op = rec.ops[p][next[p]];
    if (op.channel < 0 || static_cast<std::size_t>(op.channel) >= nc) throw std::invalid_argument("replay: operation on an unknown channel");
    const auto c = static_cast<std::size_t>(op.channel);
    bool ok = false;
    if (op.kind == Kind::write) {
      if (occ[c] < depths[c]) {
        ++occ[c];
        r.high_water[c] = std::max(r.high_water[c], occ[c]);
        wake(blocked_reader[c], now, e.process, next[p]);
        ok = true;
      } else {
        blocked_writer[c] = e.process;
      }
    } else if (op.kind == Kind::read) {
      if (occ[c] > 0) {
        --occ[c];
        wake(blocked_writer[c], now, e.process, next[p]);
        ok = true;
      } else {
        blocked_reader[c] = e.process;
      }
    } else {  // end of stream: the producer has finished and the channel is drained
      if (closed[c] && occ[c] == 0) ok = true;
      else if (occ[c] == 0) blocked_reader[c] = e.process;
      else throw std::invalid_argument("replay: '" + rec.processes[p] + "' read end-of-stream of '" + rec.channels[c].name +
                                       "' with tokens left: an inconsistent record");
    }
    if (ok) {
      if (critical_path && retrying[p]) cause[p][next[p]] = woken_by[p];
      retrying[p] = 0;
      ++next[p];
      schedule_next(e.process, now);
    } else {
      waits_on[p] = op.channel;
      blocked_since[p] = now;
    }
  }
  if (live > 0) {
    r.deadlocked = true;
    r.makespan_ns = now;
    for (std::size_t p = 0; p < np; ++p)
      if (!done[p] && waits_on[p] >= 0)
        (rec.ops[p][next[p]].kind == Kind::write ? r.full_ns : r.empty_ns)[static_cast<std::size_t>(waits_on[p])] += now - blocked_since[p];
    std::ostringstream m;
    m << "replay deadlocks: " << live << " process" << (live == 1 ? "" : "es") << " cannot go on\n";
    for (std::size_t p = 0; p < np; ++p) {
      if (done[p] || waits_on[p] < 0) continue;
      const auto c = static_cast<std::size_t>(waits_on[p]);
      const bool writing = rec.ops[p][next[p]].kind == Kind::write;
      m << "  '" << rec.processes[p] << "' waits to " << (writing ? "write" : "read") << " '" << rec.channels[c].name
        << "' (" << (writing ? "FULL" : "EMPTY") << ", depth ";
      if (depths[c] == kUnboundedDepth) m << "unbounded";
      else m << depths[c];
      m << ")\n";
      if (std::find(r.deadlock_channels.begin(), r.deadlock_channels.end(), waits_on[p]) == r.deadlock_channels.end())
        r.deadlock_channels.push_back(waits_on[p]);
    }
    r.message = m.str();
  }
  if (critical_path && !r.deadlocked) {
    // Walk back from the last process to finish: its own work is on the path and leads to its
    // previous operation; an operation that had to wait leads to the one that woke it (at the
    // same time). The work met on the way adds up to the makespan.
    r.critical_ns.assign(np, 0);
    std::size_t last = 0;
    std::uint64_t latest = 0;
    for (std::size_t p = 0; p < np; ++p)
      if (finish_at[p] >= latest) {
        latest = finish_at[p];
        last = p;
      }
    std::size_t p = last, k = rec.ops[last].size();
    std::size_t steps = 0, budget = np + 1;
    for (const auto& v : rec.ops) budget += v.size();
    for (;;) {
      if (++steps > 2 * budget) throw std::logic_error("replay: the critical path does not end");
      const Cause c = cause[p][k];
      if (c.q >= 0) {
        p = static_cast<std::size_t>(c.q);
        k = c.j;
        continue;
      }
      r.critical_ns[p] += k == rec.ops[p].size() ? rec.tail_ns[p] : rec.ops[p][k].work_ns;
      if (k == 0) break;
      --k;
    }
  }
  return r;
}

FifoSizing size_fifos(const ServiceRecord& rec, const FifoSizingOptions& options) {
  FifoSizing s;
  const std::size_t nc = rec.channels.size();
  const ReplayResult inf = replay(rec, std::vector<std::size_t>(nc, kUnboundedDepth));
  s.replays = 1;
  s.unbounded_makespan_ns = inf.makespan_ns;
  for (std::size_t c = 0; c < nc; ++c) {
    SizedChannel sc;
    sc.name = rec.channels[c].name;
    sc.out_port = rec.channels[c].out_port;
    sc.depth_given = rec.channels[c].depth;
    sc.high_water_seen = rec.channels[c].high_water;
    sc.high_water_unbounded = inf.high_water[c];
    sc.depth_needed = std::max<std::size_t>(1, inf.high_water[c]);
    s.channels.push_back(std::move(sc));
  }
  std::vector<std::size_t> given(nc);
  for (std::size_t c = 0; c < nc; ++c) given[c] = std::max<std::size_t>(1, rec.channels[c].depth);
  const ReplayResult at_given = replay(rec, given);
  ++s.replays;
  s.given_deadlocks = at_given.deadlocked;
  s.given_makespan_ns = at_given.deadlocked ? 0 : at_given.makespan_ns;
  if (inf.deadlocked) {
    s.message = "the record deadlocks even with unbounded channels (a true deadlock: depth cannot help)\n" + inf.message;
    return s;
  }
  const double limit = static_cast<double>(inf.makespan_ns) * (1.0 + options.max_slowdown);
  std::vector<std::size_t> depth = s.depths();
  auto good = [&]() {
    ++s.replays;
    const ReplayResult r = replay(rec, depth);
    return !r.deadlocked && static_cast<double>(r.makespan_ns) <= limit;
  };
  if (!good()) throw std::logic_error("size_fifos: the high-water depths do not reproduce the unbounded schedule");
  for (s.passes = 1; s.passes <= options.max_passes; ++s.passes) {
    bool changed = false;
    for (std::size_t c = 0; c < nc; ++c) {
      std::size_t lo = 1, hi = depth[c];  // hi is known good
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        depth[c] = mid;
        if (good()) hi = mid;
        else lo = mid + 1;
      }
      if (hi != s.channels[c].depth_needed) changed = true;
      depth[c] = hi;
      s.channels[c].depth_needed = hi;
    }
    if (!changed) break;
  }
  s.passes = std::min(s.passes, options.max_passes);
  const ReplayResult fin = replay(rec, depth);
  ++s.replays;
  s.sized_makespan_ns = fin.makespan_ns;
  s.sized = true;
  return s;
}

std::vector<std::size_t> FifoSizing::depths() const {
  std::vector<std::size_t> d;
  d.reserve(channels.size());
  for (const auto& c : channels) d.push_back(c.depth_needed);
  return d;
}

const SizedChannel& FifoSizing::channel(const std::string& name) const {
  for (const auto& c : channels)
    if (c.name == name) return c;
  throw std::out_of_range("no channel '" + name + "' in the FIFO sizing");
}

std::string FifoSizing::to_text() const {
  std::ostringstream o;
  std::size_t w = 7;
  for (const auto& c : channels) w = std::max(w, c.name.size());
  o << std::left << std::setw(static_cast<int>(w)) << "channel" << std::right << "  given  needed  max-seen  max-unbounded\n";
  for (const auto& c : channels)
    o << std::left << std::setw(static_cast<int>(w)) << c.name << std::right << std::setw(7) << c.depth_given
      << std::setw(8) << c.depth_needed << std::setw(10) << c.high_water_seen << std::setw(15) << c.high_water_unbounded
      << "\n";
  o << std::fixed << std::setprecision(3);
  if (!sized) {
    o << message;
    return o.str();
  }
  o << "replayed makespan: unbounded " << static_cast<double>(unbounded_makespan_ns) / 1e6 << " ms, sized "
    << static_cast<double>(sized_makespan_ns) / 1e6 << " ms, as built ";
  if (given_deadlocks) o << "DEADLOCKS";
  else o << static_cast<double>(given_makespan_ns) / 1e6 << " ms";
  o << "; " << replays << " replays, " << passes << " pass" << (passes == 1 ? "" : "es") << "\n";
  return o.str();
}

}  // namespace mcpl
