#include "mcpl/runtime/record_replicas.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace mcpl {

std::string to_string(StageShape s) { return s == StageShape::split ? "split" : "round_robin"; }

namespace {

using Op = ServiceRecord::Op;
using Kind = ServiceRecord::OpKind;

[[noreturn]] void refuse(const std::string& stage, const std::string& why) {
  throw std::invalid_argument("stage '" + stage + "': " + why);
}

// The stage's processes in the record: the stage alone ("name"), or its numbered replicas with
// the distribute / collect glue of replicate().
struct StageProcs {
  int single = -1, distribute = -1, collect = -1;
  std::vector<int> numbered;  // name/0 .. name/(k-1), in order
  std::vector<int> all;       // every process of the stage
  std::size_t replicas() const { return single >= 0 ? 1 : numbered.size(); }
};

std::string kind_of(const ServiceRecord& rec, int p) {
  return p >= 0 && static_cast<std::size_t>(p) < rec.kinds.size() ? rec.kinds[static_cast<std::size_t>(p)] : "";
}

StageProcs find_stage(const ServiceRecord& rec, const std::string& stage) {
  StageProcs s;
  std::map<std::size_t, int> numbered;
  const std::string prefix = stage + "/";
  for (std::size_t i = 0; i < rec.processes.size(); ++i) {
    const std::string& n = rec.processes[i];
    if (n == stage) {
      s.single = static_cast<int>(i);
    } else if (n.size() > prefix.size() && n.compare(0, prefix.size(), prefix) == 0) {
      const std::string rest = n.substr(prefix.size());
      if (rest == "distribute") s.distribute = static_cast<int>(i);
      else if (rest == "collect") s.collect = static_cast<int>(i);
      else if (std::all_of(rest.begin(), rest.end(), [](unsigned char c) { return std::isdigit(c) != 0; }) && rest.size() < 7)
        numbered[static_cast<std::size_t>(std::stoul(rest))] = static_cast<int>(i);
      else continue;
    } else {
      continue;
    }
    s.all.push_back(static_cast<int>(i));
  }
  for (const auto& [j, p] : numbered) {
    if (j != s.numbered.size()) refuse(stage, "its replicas are not numbered 0.." + std::to_string(numbered.size() - 1));
    s.numbered.push_back(p);
  }
  return s;
}

// The only channel with `p` at the given end; -1 if none, refused if several.
int only_channel(const ServiceRecord& rec, int p, bool as_consumer, const std::string& stage) {
  int found = -1;
  for (std::size_t c = 0; c < rec.channels.size(); ++c) {
    if ((as_consumer ? rec.channels[c].consumer : rec.channels[c].producer) != p) continue;
    if (found >= 0)
      refuse(stage, "'" + rec.processes[static_cast<std::size_t>(p)] + "' has more than one " + (as_consumer ? "input" : "output"));
    found = static_cast<int>(c);
  }
  return found;
}

// A per-token map's operations: read a token, write its result, ..., read end-of-stream.
struct MapWork {
  std::vector<std::uint64_t> before_read, before_write;
  std::uint64_t end = 0, tail = 0;
};
MapWork parse_map(const ServiceRecord& rec, int p, int in, int out, const std::string& stage) {
  MapWork w;
  bool want_read = true;
  const auto& ops = rec.ops[static_cast<std::size_t>(p)];
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const Op& o = ops[k];
    if (want_read && o.kind == Kind::read && o.channel == in) {
      w.before_read.push_back(o.work_ns);
      want_read = false;
    } else if (!want_read && o.kind == Kind::write && o.channel == out) {
      w.before_write.push_back(o.work_ns);
      want_read = true;
    } else if (want_read && o.kind == Kind::read_end && o.channel == in) {
      w.end += o.work_ns;
    } else {
      refuse(stage, "'" + rec.processes[static_cast<std::size_t>(p)] + "' is not a per-token map in the record (operation " +
                        std::to_string(k) + " is a " + (o.kind == Kind::write ? "write" : o.kind == Kind::read ? "read" : "read of end") +
                        " where one " + (want_read ? "read of its input" : "write of its output") + " was due)");
    }
  }
  if (!want_read) refuse(stage, "'" + rec.processes[static_cast<std::size_t>(p)] + "' read a token it wrote no result for");
  w.tail = rec.tail_ns[static_cast<std::size_t>(p)];
  return w;
}

std::string strip_digits(const std::string& s) {
  std::size_t e = s.size();
  while (e > 0 && std::isdigit(static_cast<unsigned char>(s[e - 1])) != 0) --e;
  return s.substr(0, e);
}
std::string after_arrow(const std::string& name) {
  const auto a = name.find(" -> ");
  return a == std::string::npos ? name : name.substr(a + 4);
}

// The record without the stage's processes and the channels `dropped`; indices remapped. The
// rebuilt stage is appended to it.
struct Rebuild {
  ServiceRecord out;
  std::vector<int> proc_of, chan_of;  // old index -> new, -1 when dropped

  Rebuild(const ServiceRecord& rec, const std::vector<int>& procs, const std::vector<char>& dropped) {
    out.truncated = rec.truncated;
    out.completed = rec.completed;
    proc_of.assign(rec.processes.size(), -1);
    chan_of.assign(rec.channels.size(), -1);
    std::vector<char> in_stage(rec.processes.size(), 0);
    for (int p : procs) in_stage[static_cast<std::size_t>(p)] = 1;
    for (std::size_t p = 0; p < rec.processes.size(); ++p) {
      if (in_stage[p]) continue;
      proc_of[p] = static_cast<int>(out.processes.size());
      out.processes.push_back(rec.processes[p]);
      out.kinds.push_back(p < rec.kinds.size() ? rec.kinds[p] : "");
    }
    for (std::size_t c = 0; c < rec.channels.size(); ++c) {
      if (dropped[c]) continue;
      chan_of[c] = static_cast<int>(out.channels.size());
      ServiceRecord::ChannelInfo ci = rec.channels[c];
      ci.producer = ci.producer >= 0 ? proc_of[static_cast<std::size_t>(ci.producer)] : -1;
      ci.consumer = ci.consumer >= 0 ? proc_of[static_cast<std::size_t>(ci.consumer)] : -1;
      out.channels.push_back(std::move(ci));
    }
    out.ops.resize(out.processes.size());
    out.tail_ns.resize(out.processes.size());
    for (std::size_t p = 0; p < rec.processes.size(); ++p) {
      if (in_stage[p]) continue;
      const auto np = static_cast<std::size_t>(proc_of[p]);
      out.tail_ns[np] = rec.tail_ns[p];
      for (const Op& o : rec.ops[p]) {
        const int c = o.channel >= 0 ? chan_of[static_cast<std::size_t>(o.channel)] : -1;
        out.ops[np].push_back({o.work_ns, c, o.kind});  // -1: a dropped channel, rewritten by the caller
      }
    }
  }
  // (Counts, ServiceRecord::counts, do not carry over: price them before rewriting a record.)
  int add_process(const std::string& name, const std::string& kind) {
    out.processes.push_back(name);
    out.kinds.push_back(kind);
    out.ops.emplace_back();
    out.tail_ns.push_back(0);
    return static_cast<int>(out.processes.size() - 1);
  }
  int add_channel(const std::string& out_port, const std::string& in_port, int producer, int consumer, std::size_t depth) {
    ServiceRecord::ChannelInfo ci;
    ci.out_port = out_port;
    ci.name = out_port + " -> " + in_port;
    ci.producer = producer;
    ci.consumer = consumer;
    ci.depth = depth;
    out.channels.push_back(std::move(ci));
    return static_cast<int>(out.channels.size() - 1);
  }
};

ServiceRecord round_robin(const ServiceRecord& rec, const std::string& stage, const StageProcs& s, std::size_t to) {
  const std::size_t k = s.replicas();
  const int entry = k == 1 ? s.single : s.distribute, exit = k == 1 ? s.single : s.collect;
  if (entry < 0 || exit < 0) refuse(stage, "a replicated stage needs its distribute and collect processes in the record");
  std::vector<char> in_stage(rec.processes.size(), 0);
  for (int p : s.all) in_stage[static_cast<std::size_t>(p)] = 1;
  int cin = -1, cout = -1;
  std::vector<char> internal(rec.channels.size(), 0);
  std::size_t internal_depth = 0;
  for (std::size_t c = 0; c < rec.channels.size(); ++c) {
    const auto& ch = rec.channels[c];
    const bool from = ch.producer >= 0 && in_stage[static_cast<std::size_t>(ch.producer)];
    const bool into = ch.consumer >= 0 && in_stage[static_cast<std::size_t>(ch.consumer)];
    if (from && into) {
      internal[c] = 1;
      if (internal_depth == 0) internal_depth = ch.depth;
    } else if (into) {
      if (cin >= 0 || ch.consumer != entry) refuse(stage, "it has more than one input stream");
      cin = static_cast<int>(c);
    } else if (from) {
      if (cout >= 0 || ch.producer != exit) refuse(stage, "it has more than one output stream");
      cout = static_cast<int>(c);
    }
  }
  if (cin < 0 || cout < 0) refuse(stage, "it has no input or no output stream in the record");
  if (internal_depth == 0) internal_depth = rec.channels[static_cast<std::size_t>(cin)].depth;

  // Each token's work, wherever it was: replica i mod k, its (i / k)-th token.
  std::vector<MapWork> reps;
  for (std::size_t j = 0; j < k; ++j) {
    const int p = k == 1 ? s.single : s.numbered[j];
    reps.push_back(parse_map(rec, p, only_channel(rec, p, true, stage), only_channel(rec, p, false, stage), stage));
  }
  std::size_t n = 0;
  for (const auto& r : reps) n += r.before_read.size();
  for (std::size_t j = 0; j < k; ++j)
    if (reps[j].before_read.size() != n / k + (j < n % k ? 1 : 0))
      refuse(stage, "its replicas did not take the tokens in turn (replica " + std::to_string(j) + " took " +
                        std::to_string(reps[j].before_read.size()) + " of " + std::to_string(n) + ")");
  std::vector<std::uint64_t> rr(n), rw(n), dr(n, 0), dw(n, 0), cr(n, 0), cw(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    rr[i] = reps[i % k].before_read[i / k];
    rw[i] = reps[i % k].before_write[i / k];
  }
  std::uint64_t d_end = 0, d_tail = 0, c_end = 0, c_tail = 0;
  if (k > 1) {  // the glue's own per-token work
    std::size_t a = 0, b = 0;
    for (const Op& o : rec.ops[static_cast<std::size_t>(s.distribute)]) {
      if (o.kind == Kind::read && a < n) dr[a++] = o.work_ns;
      else if (o.kind == Kind::write && b < n) dw[b++] = o.work_ns;
      else d_end += o.work_ns;
    }
    d_tail = rec.tail_ns[static_cast<std::size_t>(s.distribute)];
    a = b = 0;
    for (const Op& o : rec.ops[static_cast<std::size_t>(s.collect)]) {
      if (o.kind == Kind::read && a < n) cr[a++] = o.work_ns;
      else if (o.kind == Kind::write && b < n) cw[b++] = o.work_ns;
      else c_end += o.work_ns;
    }
    c_tail = rec.tail_ns[static_cast<std::size_t>(s.collect)];
  }

  const std::string stage_kind = kind_of(rec, s.single >= 0 ? s.single : (s.numbered.empty() ? -1 : s.numbered[0]));
  Rebuild rb(rec, s.all, internal);
  ServiceRecord& out = rb.out;
  const int in_c = rb.chan_of[static_cast<std::size_t>(cin)], out_c = rb.chan_of[static_cast<std::size_t>(cout)];
  // (By index: adding channels moves them.)
  auto cin_info = [&]() -> ServiceRecord::ChannelInfo& { return out.channels[static_cast<std::size_t>(in_c)]; };
  auto cout_info = [&]() -> ServiceRecord::ChannelInfo& { return out.channels[static_cast<std::size_t>(out_c)]; };
  const std::string downstream = after_arrow(rec.channels[static_cast<std::size_t>(cout)].name);
  auto op = [](std::uint64_t w, int c, Kind kind) { return Op{w, c, kind}; };
  if (to == 1) {
    const int p = rb.add_process(stage, stage_kind);
    auto& ops = out.ops[static_cast<std::size_t>(p)];
    for (std::size_t i = 0; i < n; ++i) {
      ops.push_back(op(rr[i], in_c, Kind::read));
      ops.push_back(op(rw[i], out_c, Kind::write));
    }
    ops.push_back(op(reps[0].end, in_c, Kind::read_end));
    out.tail_ns[static_cast<std::size_t>(p)] = reps[0].tail;
    cin_info().consumer = p;
    cin_info().name = cin_info().out_port + " -> " + stage + ".in";
    cout_info().producer = p;
    cout_info().out_port = stage + ".out";
    cout_info().name = cout_info().out_port + " -> " + downstream;
    return out;
  }
  const int dist = rb.add_process(stage + "/distribute", "distribute");
  std::vector<int> rep(to);
  for (std::size_t j = 0; j < to; ++j) rep[j] = rb.add_process(stage + "/" + std::to_string(j), stage_kind);
  const int coll = rb.add_process(stage + "/collect", "collect");
  std::vector<int> d2r(to), r2c(to);
  for (std::size_t j = 0; j < to; ++j) {
    const std::string r = stage + "/" + std::to_string(j);
    d2r[j] = rb.add_channel(stage + "/distribute.out" + std::to_string(j), r + ".in", dist, rep[j], internal_depth);
    r2c[j] = rb.add_channel(r + ".out", stage + "/collect.in" + std::to_string(j), rep[j], coll, internal_depth);
  }
  auto& dops = out.ops[static_cast<std::size_t>(dist)];
  auto& cops = out.ops[static_cast<std::size_t>(coll)];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i % to;
    dops.push_back(op(dr[i], in_c, Kind::read));
    dops.push_back(op(dw[i], d2r[j], Kind::write));
    auto& rops = out.ops[static_cast<std::size_t>(rep[j])];
    rops.push_back(op(rr[i], d2r[j], Kind::read));
    rops.push_back(op(rw[i], r2c[j], Kind::write));
    cops.push_back(op(cr[i], r2c[j], Kind::read));
    cops.push_back(op(cw[i], out_c, Kind::write));
  }
  dops.push_back(op(d_end, in_c, Kind::read_end));
  out.tail_ns[static_cast<std::size_t>(dist)] = d_tail;
  // The collect reads end-of-stream where the next token would have come from, then checks
  // every replica has ended (replicate()'s Collect).
  cops.push_back(op(c_end, r2c[n % to], Kind::read_end));
  for (std::size_t j = 0; j < to; ++j) cops.push_back(op(0, r2c[j], Kind::read_end));
  out.tail_ns[static_cast<std::size_t>(coll)] = c_tail;
  for (std::size_t j = 0; j < to; ++j) {
    auto& rops = out.ops[static_cast<std::size_t>(rep[j])];
    rops.push_back(op(reps[j % k].end, d2r[j], Kind::read_end));
    out.tail_ns[static_cast<std::size_t>(rep[j])] = reps[j % k].tail;
  }
  cin_info().consumer = dist;
  cin_info().name = cin_info().out_port + " -> " + stage + "/distribute.in";
  cout_info().producer = coll;
  cout_info().out_port = stage + "/collect.out";
  cout_info().name = cout_info().out_port + " -> " + downstream;
  return out;
}

ServiceRecord split(const ServiceRecord& rec, const std::string& stage, const StageProcs& s, std::size_t to) {
  std::vector<int> cores = s.single >= 0 ? std::vector<int>{s.single} : s.numbered;
  if (s.distribute >= 0 || s.collect >= 0) refuse(stage, "a split stage has no distribute or collect");
  const std::size_t k = cores.size();
  std::vector<int> in(k), outc(k);
  int feeder = -1, drain = -1;
  for (std::size_t c = 0; c < k; ++c) {
    in[c] = only_channel(rec, cores[c], true, stage);
    outc[c] = only_channel(rec, cores[c], false, stage);
    if (in[c] < 0 || outc[c] < 0) refuse(stage, "core '" + rec.processes[static_cast<std::size_t>(cores[c])] + "' has no input or output");
    const int f = rec.channels[static_cast<std::size_t>(in[c])].producer, d = rec.channels[static_cast<std::size_t>(outc[c])].consumer;
    if ((feeder >= 0 && f != feeder) || (drain >= 0 && d != drain)) refuse(stage, "its cores are not fed by one process and drained by one");
    feeder = f;
    drain = d;
  }
  // Each job's work over all cores.
  std::vector<MapWork> w;
  for (std::size_t c = 0; c < k; ++c) w.push_back(parse_map(rec, cores[c], in[c], outc[c], stage));
  const std::size_t jobs = w[0].before_read.size();
  for (const auto& x : w)
    if (x.before_read.size() != jobs) refuse(stage, "its cores did not each take every job");
  std::vector<std::uint64_t> R(jobs, 0), W(jobs, 0);
  std::uint64_t end = 0, tail = 0;
  for (const auto& x : w) {
    for (std::size_t j = 0; j < jobs; ++j) {
      R[j] += x.before_read[j];
      W[j] += x.before_write[j];
    }
    end += x.end;
    tail += x.tail;
  }

  std::vector<char> dropped(rec.channels.size(), 0);
  std::vector<int> core_of_in(rec.channels.size(), -1), core_of_out(rec.channels.size(), -1);
  for (std::size_t c = 0; c < k; ++c) {
    dropped[static_cast<std::size_t>(in[c])] = dropped[static_cast<std::size_t>(outc[c])] = 1;
    core_of_in[static_cast<std::size_t>(in[c])] = static_cast<int>(c);
    core_of_out[static_cast<std::size_t>(outc[c])] = static_cast<int>(c);
  }
  Rebuild rb(rec, cores, dropped);
  ServiceRecord& out = rb.out;
  const int f = rb.proc_of[static_cast<std::size_t>(feeder)], d = rb.proc_of[static_cast<std::size_t>(drain)];
  const std::size_t depth = rec.channels[static_cast<std::size_t>(in[0])].depth;
  const std::string feed_port = strip_digits(rec.channels[static_cast<std::size_t>(in[0])].out_port);
  const std::string drain_port = strip_digits(after_arrow(rec.channels[static_cast<std::size_t>(outc[0])].name));
  std::vector<int> nin(to), nout(to), ncore(to);
  const std::string core_kind = kind_of(rec, cores.empty() ? -1 : cores[0]);
  for (std::size_t c = 0; c < to; ++c) ncore[c] = rb.add_process(stage + "/" + std::to_string(c), core_kind);
  for (std::size_t c = 0; c < to; ++c) {
    const std::string core = stage + "/" + std::to_string(c);
    nin[c] = rb.add_channel(feed_port + std::to_string(c), core + ".in", f, ncore[c], depth);
    nout[c] = rb.add_channel(core + ".out", drain_port + std::to_string(c), ncore[c], d, depth);
    auto& ops = out.ops[static_cast<std::size_t>(ncore[c])];
    const auto share = [&](std::uint64_t x) { return x / to + (c < x % to ? 1 : 0); };  // the shares add up to x
    for (std::size_t j = 0; j < jobs; ++j) {
      ops.push_back({share(R[j]), nin[c], Kind::read});
      ops.push_back({share(W[j]), nout[c], Kind::write});
    }
    ops.push_back({share(end), nin[c], Kind::read_end});
    out.tail_ns[static_cast<std::size_t>(ncore[c])] = share(tail);
  }
  // The feeder's writes of one job to every core, and the drain's reads of one result from
  // every core, become the same over the new cores (the work before the first counts for all).
  auto rewrite = [&](int old_p, int new_p, bool writes) {
    const auto& old_ops = rec.ops[static_cast<std::size_t>(old_p)];
    std::vector<Op> ops;
    std::size_t at = 0;
    const std::vector<int>& core_of = writes ? core_of_in : core_of_out;
    const std::string who = "'" + rec.processes[static_cast<std::size_t>(old_p)] + "'";
    while (at < old_ops.size()) {
      const Op& o = old_ops[at];
      const int c = o.channel >= 0 ? core_of[static_cast<std::size_t>(o.channel)] : -1;
      if (c < 0) {
        ops.push_back({o.work_ns, rb.chan_of[static_cast<std::size_t>(o.channel)], o.kind});
        ++at;
        continue;
      }
      if (o.kind == Kind::read_end) {
        ops.push_back({o.work_ns, nout[std::min<std::size_t>(static_cast<std::size_t>(c), to - 1)], Kind::read_end});
        ++at;
        continue;
      }
      std::uint64_t work = 0;
      for (std::size_t e = 0; e < k; ++e, ++at) {
        const Op& x = at < old_ops.size() ? old_ops[at] : o;
        if (at >= old_ops.size() || x.kind != (writes ? Kind::write : Kind::read) || core_of[static_cast<std::size_t>(x.channel)] != static_cast<int>(e))
          refuse(stage, who + " does not " + (writes ? "write each job to" : "read each result from") + " every core in turn");
        work += x.work_ns;
      }
      for (std::size_t e = 0; e < to; ++e) ops.push_back({e == 0 ? work : 0, writes ? nin[e] : nout[e], writes ? Kind::write : Kind::read});
    }
    out.ops[static_cast<std::size_t>(new_p)] = std::move(ops);
  };
  rewrite(feeder, f, true);
  rewrite(drain, d, false);
  return out;
}

}  // namespace

std::size_t replicas_in_record(const ServiceRecord& rec, const std::string& stage, StageShape) {
  return find_stage(rec, stage).replicas();
}

ServiceRecord with_replicas(const ServiceRecord& rec, const std::string& stage, StageShape shape, std::size_t replicas) {
  if (replicas < 1) refuse(stage, "the number of replicas must be at least 1");
  if (rec.truncated) refuse(stage, "the service record is truncated (RunOptions::service_op_cap)");
  const StageProcs s = find_stage(rec, stage);
  if (s.replicas() == 0) throw std::invalid_argument("no stage '" + stage + "' in the service record");
  return shape == StageShape::split ? split(rec, stage, s, replicas) : round_robin(rec, stage, s, replicas);
}

}  // namespace mcpl
