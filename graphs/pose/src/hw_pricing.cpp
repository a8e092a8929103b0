// The pose graph's operations priced in the FPGA's cycles (mcpl/pose/hw_model.hpp).
//
// How an operation is priced, by its process's kind and the channel it is on:
//   raster_core, pairwise_core   the write after a firing that declared counts costs the kernel's
//                                cycles (CycleModel); their reads are stream operations
//   a whole set or message        M slots (per_set_slot each): the set streamed to or from the
//                                iteration memory; the resampler's first write of an iteration
//                                adds its cumulative sum and draws, the message memory's its
//                                normalisation (one pass of M)
//   any other stream operation    a pipelined loop at II=1 touches each of its streams once per
//                                cycle: an operation costs per_token when its channel was already
//                                touched since the last priced operation (a new round of the
//                                loop), else nothing (a fan-out of one particle to four streams
//                                is one cycle, not four)
//   estimates                     the host's, outside the region: nothing
#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "graph_processes.hpp"
#include "mcpl/pose/hw_model.hpp"
#include "mcpl/runtime/errors.hpp"
#include "mcpl/runtime/record_replicas.hpp"

namespace mcpl::pose {

namespace {

using Op = ServiceRecord::Op;
using Kind = ServiceRecord::OpKind;

// Which channels of the record carry whole sets or messages (by their token type).
std::vector<char> set_channels(const Problem& p, const ServiceRecord& rec) {
  EstimateResult unused;
  const Graph g = build_graph(p, unused, {});
  const std::set<std::string> set_types{type_name<stages::BeliefToken>(), type_name<stages::MessageToken>(), type_name<stages::EstimateToken>()};
  std::map<std::string, bool> by_name;
  for (const auto& c : g.channels()) by_name[c->name()] = set_types.count(c->type_name()) > 0;
  std::vector<char> out(rec.channels.size(), 0);
  for (std::size_t c = 0; c < rec.channels.size(); ++c) {
    const auto it = by_name.find(rec.channels[c].name);
    if (it == by_name.end())
      throw std::invalid_argument("hardware model: the record's channel '" + rec.channels[c].name + "' is not in the design's graph (a record of another design?)");
    out[c] = it->second;
  }
  return out;
}

std::uint64_t cycles(double x) { return static_cast<std::uint64_t>(x + 0.5); }

}  // namespace

hw::PriceFn pose_pricer(const std::vector<std::string>& kinds, const std::vector<char>& is_set, double M, const CycleModel& m) {
  // Per process: channels touched since its last priced operation, and whether its last
  // operation was a read (for the resampler's and the message memory's compute pass). The
  // pricer is called in each process's operation order (hw::priced_in_cycles).
  auto touched = std::make_shared<std::vector<std::set<int>>>(kinds.size());
  auto after_read = std::make_shared<std::vector<char>>(kinds.size(), 0);
  return [=](std::size_t proc, std::size_t, const Op& op, const std::array<std::uint32_t, 4>* n) -> std::uint64_t {
    const std::string& kind = kinds.at(proc);
    std::set<int>& seen = (*touched)[proc];
    const bool was_read = (*after_read)[proc] != 0;
    (*after_read)[proc] = op.kind != Kind::write;
    if (kind == "estimates") return 0;
    if (op.kind == Kind::read_end) return 0;
    if (n && kind == "raster_core") {
      seen.clear();
      const auto& c = *n;  // vertices, triangles, fragments, window cells
      return cycles(m.raster_latency + m.per_vertex * c[0] + m.per_triangle * c[1] + m.per_fragment * c[2] + m.window_passes * m.per_window_cell * c[3]);
    }
    if (n && kind == "pairwise_core") {
      seen.clear();
      return cycles(m.pairwise_latency + m.per_pair * (*n)[0]);
    }
    if (op.channel >= 0 && is_set.at(static_cast<std::size_t>(op.channel))) {
      seen.clear();
      double c = M * m.per_set_slot;
      if (op.kind == Kind::write && was_read) {
        if (kind == "resampler") c += m.resample_passes * M * m.per_set_slot;
        if (kind == "message_memory") c += M * m.per_set_slot;
      }
      return cycles(c);
    }
    if (seen.count(op.channel)) {
      seen.clear();
      seen.insert(op.channel);
      return cycles(m.per_token);
    }
    const bool first = seen.empty();
    seen.insert(op.channel);
    return first ? cycles(m.per_token) : 0;
  };
}

ServiceRecord price_record(const Problem& p, const ServiceRecord& cpu, const CycleModel& m) {
  if (cpu.kinds.size() != cpu.processes.size()) throw std::invalid_argument("hardware model: the service record names no process kinds");
  return hw::priced_in_cycles(cpu, pose_pricer(cpu.kinds, set_channels(p, cpu), p.particles(), m));
}

std::string to_string(Architecture a) { return a == Architecture::shared ? "shared" : "per-stream"; }

namespace {

// The shared datapath: each stream's processes replayed alone (the datapath takes the streams
// in turn), then every node's resampler; the times add up.
hw::TimingPrediction predict_shared(const Problem& p, const ServiceRecord& priced, double clock_mhz, std::uint64_t startup) {
  const std::size_t np = priced.processes.size();
  hw::TimingPrediction t;
  t.critical_cycles.assign(np, 0);
  for (const auto& c : priced.channels) t.channels.push_back({c.name, 0, 0, c.depth, 0});
  std::uint64_t total = 0;
  for (const Stream& s : p.streams) {
    const std::string prefix = s.name + "/";
    std::vector<char> keep(np, 0);
    std::vector<std::size_t> back;  // sub-record process -> record process
    for (std::size_t q = 0; q < np; ++q)
      if (priced.processes[q].rfind(prefix, 0) == 0 && priced.kinds[q] != "resampler" && priced.kinds[q] != "estimates") {
        keep[q] = 1;
        back.push_back(q);
      }
    const ServiceRecord sub = hw::sub_record(priced, keep);
    std::vector<std::size_t> depths;
    for (const auto& c : sub.channels) depths.push_back(c.depth);
    const ReplayResult rr = replay(sub, depths, /*critical_path=*/true);
    if (rr.deadlocked) {
      t.deadlocked = true;
      t.deadlock += "stream " + s.name + ": " + rr.message;
      continue;
    }
    total += rr.makespan_ns;
    for (std::size_t k = 0; k < back.size(); ++k) t.critical_cycles[back[k]] += rr.critical_ns[k];
    for (std::size_t c = 0; c < sub.channels.size(); ++c)
      for (auto& whole : t.channels)
        if (whole.name == sub.channels[c].name) {
          whole.full_cycles += rr.full_ns[c];
          whole.empty_cycles += rr.empty_ns[c];
          whole.high_water = std::max(whole.high_water, rr.high_water[c]);
        }
  }
  for (std::size_t q = 0; q < np; ++q)
    if (priced.kinds[q] == "resampler") {
      const std::uint64_t w = hw::total_work(priced, q);
      total += w;
      t.critical_cycles[q] += w;
    }
  t.cycles = total + startup * static_cast<std::uint64_t>(p.iterations());
  t.ms_per_iteration = static_cast<double>(t.cycles) / p.iterations() / (clock_mhz * 1e3);
  return t;
}

}  // namespace

HardwareTiming predict_hardware(const Problem& p, const ServiceRecord& cpu, const CycleModel& m, const hw::Device& device, Architecture a) {
  return predict_priced(p, price_record(p, cpu, m), m, device, a);
}

ServiceRecord with_design_cores(const Problem& target, const ServiceRecord& priced) {
  ServiceRecord rec = priced;
  for (const ReplicableStage& st : replicable_stages(target)) {
    const StageShape shape = st.split ? StageShape::split : StageShape::round_robin;
    const std::size_t want = static_cast<std::size_t>(st.replicas);
    if (replicas_in_record(rec, st.name, shape) != want) rec = with_replicas(rec, st.name, shape, want);
  }
  return rec;
}

HardwareTiming predict_priced(const Problem& p, const ServiceRecord& priced, const CycleModel& m, const hw::Device& device, Architecture a) {
  HardwareTiming h;
  h.architecture = a;
  if (a == Architecture::shared) {
    h.timing = predict_shared(p, priced, device.clock_mhz, cycles(m.startup));
  } else {
    std::vector<std::size_t> depths;
    for (const auto& c : priced.channels) depths.push_back(c.depth);
    h.timing = hw::predict_timing(priced, depths, p.iterations(), device.clock_mhz, cycles(m.startup));
  }
  h.processes = priced.processes;
  h.kinds = priced.kinds;
  h.clock_mhz = device.clock_mhz;
  h.iterations = p.iterations();
  return h;
}

ServiceRecord record_for_hardware(const Problem& p) {
  EstimateResult r;
  Graph g = build_graph(p, r, {});
  RunOptions o;
  o.executor = ExecutorKind::sequential;
  o.record_service = true;
  o.service_clock = RunOptions::ServiceClock::declared;
  o.seed = p.seed();
  RunResult run_result = run(g, o);
  if (!run_result.ok()) throw DeadlockError(*run_result.deadlock);
  if (!run_result.service) throw std::logic_error("hardware model: the run recorded no service");
  return std::move(*run_result.service);
}

HardwareTiming predict_hardware(const Problem& p, const CycleModel& m, const hw::Device& device, Architecture a) {
  return predict_hardware(p, record_for_hardware(p), m, device, a);
}

std::vector<std::pair<std::string, std::uint64_t>> HardwareTiming::critical_stages() const {
  std::map<std::string, std::uint64_t> by;
  for (std::size_t i = 0; i < processes.size() && i < timing.critical_cycles.size(); ++i) {
    if (timing.critical_cycles[i] == 0) continue;
    std::string s = processes[i];
    // A replica, a distribute or a collect counts for its stage.
    const auto slash = s.rfind('/');
    if (slash != std::string::npos) {
      const std::string last = s.substr(slash + 1);
      const bool numbered = !last.empty() && std::all_of(last.begin(), last.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
      if (numbered || last == "distribute" || last == "collect") s = s.substr(0, slash);
    }
    by[s] += timing.critical_cycles[i];
  }
  std::vector<std::pair<std::string, std::uint64_t>> out(by.begin(), by.end());
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

std::string HardwareTiming::to_text(std::size_t top) const {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  if (timing.deadlocked) {
    os << "predicted on the FPGA (" << to_string(architecture) << " datapath): DEADLOCK at synth.yaml's depths (the hardware would hang where co-simulation does)\n" << timing.deadlock;
    return os.str();
  }
  os << "predicted on the FPGA (" << to_string(architecture) << " datapath) at " << clock_mhz << " MHz: " << timing.ms_per_iteration << " ms per iteration (" << timing.cycles << " cycles for "
     << iterations << " iterations)\n";
  std::uint64_t total = 0;
  for (auto c : timing.critical_cycles) total += c;
  os << "critical path (share of the run):\n";
  std::size_t k = 0;
  for (const auto& [stage, c] : critical_stages()) {
    if (k++ == top) break;
    os << "  " << stage << "  " << 100.0 * static_cast<double>(c) / static_cast<double>(std::max<std::uint64_t>(1, total)) << " %\n";
  }
  std::vector<const hw::ChannelStall*> st;
  for (const auto& c : timing.channels)
    if (c.full_cycles > 0) st.push_back(&c);
  std::stable_sort(st.begin(), st.end(), [](const auto* a, const auto* b) { return a->full_cycles > b->full_cycles; });
  os << "streams whose producer stalls on them full (cycles):" << (st.empty() ? " none\n" : "\n");
  for (std::size_t i = 0; i < st.size() && i < top; ++i)
    os << "  " << st[i]->name << "  " << st[i]->full_cycles << " (depth " << st[i]->depth << ", max occupancy " << st[i]->high_water << ")\n";
  return os.str();
}

}  // namespace mcpl::pose
