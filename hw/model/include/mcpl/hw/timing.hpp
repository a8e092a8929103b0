#pragma once
// The hardware's time from a CPU run: the run's service record (each process's channel
// operations in order, with the counts its firings declared) priced in cycles of the FPGA, then
// replayed through the design's FIFO depths as the hardware would run it: every process its own
// circuit, a read stalls while its stream is empty, a write while it is full (the replay of
// fifo_sizing.hpp, unit-agnostic: here its unit is the cycle).
//
// The prices are the graph's business (graphs/pose/src/hw_pricing.cpp prices the pose kernels);
// this file knows only that a process's work before each operation becomes cycles.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mcpl/runtime/fifo_sizing.hpp"
#include "mcpl/runtime/profile.hpp"

namespace mcpl::hw {

// Cycles process `process` spends before its operation `op` (index `k` in its ops); `counts` are
// what the firing declared before that operation (nullptr when it declared none).
using PriceFn = std::function<std::uint64_t(std::size_t process, std::size_t k, const ServiceRecord::Op& op, const std::array<std::uint32_t, 4>* counts)>;

// The record with every operation's work replaced by its cycles (work_ns holds cycles; the tail
// after the last operation costs nothing). Counts are consumed: the result has none.
ServiceRecord priced_in_cycles(const ServiceRecord& cpu, const PriceFn& price);

struct ChannelStall {
  std::string name;
  std::uint64_t full_cycles = 0, empty_cycles = 0;  // producer blocked on it full, consumer on it empty
  std::size_t depth = 0, high_water = 0;
};

struct TimingPrediction {
  bool deadlocked = false;
  std::string deadlock;              // the replay's report: each stuck process, its stream, FULL/EMPTY
  std::uint64_t cycles = 0;          // the whole run, start-ups included
  double ms_per_iteration = 0;       // cycles / iterations at the clock
  std::vector<std::uint64_t> critical_cycles;  // per process: its work on the critical path
  std::vector<ChannelStall> channels;          // per channel of the record
};

// Replays a priced record at `depths` (one per channel; fifo_sizing.hpp's kUnboundedDepth for
// none). `startup_cycles` are added once per iteration: the region's start and the host's swap of
// the iteration memory between calls.
TimingPrediction predict_timing(const ServiceRecord& cycles, const std::vector<std::size_t>& depths, int iterations, double clock_mhz,
                                std::uint64_t startup_cycles);

}  // namespace mcpl::hw

namespace mcpl::hw {

// The part of a record that `keep` selects (one flag per process): its processes, the channels
// between two of them, and their operations; an operation on a channel to a dropped process is
// dropped and its work (the cycles before it) moves to the process's next operation, so a
// process's work is kept whole. What a datapath shared by several streams does with one of them.
ServiceRecord sub_record(const ServiceRecord& r, const std::vector<char>& keep);

// The total work of a process in a priced record (its operations' and its tail's).
std::uint64_t total_work(const ServiceRecord& r, std::size_t process);

}  // namespace mcpl::hw
