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
