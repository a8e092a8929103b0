#include "mcpl/hw/timing.hpp"

#include <stdexcept>

namespace mcpl::hw {

ServiceRecord priced_in_cycles(const ServiceRecord& cpu, const PriceFn& price) {
  if (cpu.truncated) throw std::invalid_argument("hardware model: the service record is truncated (raise RunOptions::service_op_cap)");
  ServiceRecord r = cpu;
  r.counts.clear();
  for (std::size_t p = 0; p < r.ops.size(); ++p) {
    const std::vector<ServiceRecord::Counted> none;
    const auto& counted = p < cpu.counts.size() ? cpu.counts[p] : none;
    std::size_t next = 0;  // counted is in op order
    for (std::size_t k = 0; k < r.ops[p].size(); ++k) {
      const std::array<std::uint32_t, 4>* n = nullptr;
      if (next < counted.size() && counted[next].op == k) n = &counted[next++].n;
      r.ops[p][k].work_ns = price(p, k, r.ops[p][k], n);
    }
    r.tail_ns[p] = 0;
  }
  return r;
}

TimingPrediction predict_timing(const ServiceRecord& rec, const std::vector<std::size_t>& depths, int iterations, double clock_mhz,
                                std::uint64_t startup_cycles) {
  if (iterations < 1) throw std::invalid_argument("hardware model: iterations must be at least 1");
  if (!(clock_mhz > 0)) throw std::invalid_argument("hardware model: the clock must be positive");
  const ReplayResult rr = replay(rec, depths, /*critical_path=*/true);
  TimingPrediction t;
  t.deadlocked = rr.deadlocked;
  t.deadlock = rr.message;
  t.cycles = rr.makespan_ns + startup_cycles * static_cast<std::uint64_t>(iterations);
  t.ms_per_iteration = static_cast<double>(t.cycles) / iterations / (clock_mhz * 1e3);
  t.critical_cycles = rr.critical_ns;
  for (std::size_t c = 0; c < rec.channels.size(); ++c)
    t.channels.push_back({rec.channels[c].name, rr.full_ns[c], rr.empty_ns[c], depths[c], rr.high_water[c]});
  return t;
}

}  // namespace mcpl::hw

namespace mcpl::hw {

ServiceRecord sub_record(const ServiceRecord& r, const std::vector<char>& keep) {
  if (keep.size() != r.processes.size()) throw std::invalid_argument("sub_record: one flag per process");
  ServiceRecord s;
  s.truncated = r.truncated;
  s.completed = r.completed;
  std::vector<int> proc(r.processes.size(), -1), chan(r.channels.size(), -1);
  for (std::size_t p = 0; p < r.processes.size(); ++p)
    if (keep[p]) {
      proc[p] = static_cast<int>(s.processes.size());
      s.processes.push_back(r.processes[p]);
      s.kinds.push_back(p < r.kinds.size() ? r.kinds[p] : "");
    }
  for (std::size_t c = 0; c < r.channels.size(); ++c) {
    const auto& ci = r.channels[c];
    if (ci.producer < 0 || ci.consumer < 0 || proc[static_cast<std::size_t>(ci.producer)] < 0 || proc[static_cast<std::size_t>(ci.consumer)] < 0) continue;
    chan[c] = static_cast<int>(s.channels.size());
    ServiceRecord::ChannelInfo n = ci;
    n.producer = proc[static_cast<std::size_t>(ci.producer)];
    n.consumer = proc[static_cast<std::size_t>(ci.consumer)];
    s.channels.push_back(n);
  }
  s.ops.resize(s.processes.size());
  s.tail_ns.assign(s.processes.size(), 0);
  for (std::size_t p = 0; p < r.processes.size(); ++p) {
    if (!keep[p]) continue;
    const auto np = static_cast<std::size_t>(proc[p]);
    std::uint64_t carried = 0;
    for (const auto& o : r.ops[p]) {
      const int c = o.channel >= 0 ? chan[static_cast<std::size_t>(o.channel)] : -1;
      if (c < 0) {
        carried += o.work_ns;
        continue;
      }
      s.ops[np].push_back({o.work_ns + carried, c, o.kind});
      carried = 0;
    }
    s.tail_ns[np] = r.tail_ns[p] + carried;
  }
  return s;
}

std::uint64_t total_work(const ServiceRecord& r, std::size_t p) {
  std::uint64_t w = r.tail_ns.at(p);
  for (const auto& o : r.ops.at(p)) w += o.work_ns;
  return w;
}

}  // namespace mcpl::hw
