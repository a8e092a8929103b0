#pragma once
// FIFO sizing by trace-driven simulation of the dataflow.
//
// A run with RunOptions::record_service gives, per process, the sequence of its channel
// operations with the work time before each (ServiceRecord, profile.hpp). replay() plays that
// record back under candidate channel depths as a discrete-event simulation: every process
// has its own processor (as on the FPGA, where each process is its own hardware), does the
// recorded work, then its next operation, with Kahn semantics — a read blocks while the
// channel is empty, a write while it is full, a read of end-of-stream until the producer has
// finished. Operations take no time. The answer is the makespan, or a deadlock naming the
// channels the stuck processes wait on.
//
// size_fifos() finds, per channel, the smallest depth at which the whole graph neither
// deadlocks nor runs more than `max_slowdown` (1 %) longer than with unbounded channels:
//   1. replay with every depth unbounded: the reference makespan T and each channel's
//      high-water mark H_c (a true deadlock here means depth cannot help: reported, no sizing);
//   2. start from depth_c = max(1, H_c): that replay is the unbounded schedule, makespan T;
//   3. for each channel in turn, others fixed, bisect depth_c in [1, depth_c] for the smallest
//      depth whose replay completes within T * (1 + max_slowdown);
//   4. repeat the sweep until no depth changes (at most max_passes).
// The makespan of this model cannot grow when a depth grows (each write k on a channel of depth
// D waits for read k - D: a deeper channel only drops constraints), which is what makes the
// bisection exact. The sweep is greedy: the slack is spent in channel order, so the result is a
// minimal point (no single depth can be lowered), not necessarily the smallest total.
// Cost: about passes * channels * log2(max H) replays, each O(ops * log processes).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mcpl/runtime/profile.hpp"

namespace mcpl {

inline constexpr std::size_t kUnboundedDepth = std::numeric_limits<std::size_t>::max();

struct ReplayResult {
  bool deadlocked = false;
  std::uint64_t makespan_ns = 0;        // the last process's finish (at the deadlock: its time)
  std::vector<std::size_t> high_water;  // per channel
  std::vector<int> deadlock_channels;   // the channels the stuck processes wait on
  std::string message;                  // the deadlock: each stuck process, its channel, FULL/EMPTY
  // With critical_path: per process, its work on the critical path — the chain of work and
  // wake-ups that ends at the last finish (an operation that waited leads to the one that woke
  // it). The entries add up to makespan_ns. Speeding up a process shortens the run by at most
  // its entry; one with none on the path cannot shorten it at all.
  std::vector<std::uint64_t> critical_ns;
  // Per channel: time its producer spent blocked on it full, its consumer blocked on it empty
  // (in the record's unit; until the end for a process still blocked at a deadlock).
  std::vector<std::uint64_t> full_ns, empty_ns;
};

// depths: one per channel of the record (kUnboundedDepth for no bound). Throws
// std::invalid_argument on a truncated record or a wrong number of depths.
ReplayResult replay(const ServiceRecord& record, const std::vector<std::size_t>& depths);
ReplayResult replay(const ServiceRecord& record, const std::vector<std::size_t>& depths, bool critical_path);

struct FifoSizingOptions {
  double max_slowdown = 0.01;  // a depth is enough if the makespan is within (1 + this) * T
  int max_passes = 4;
};

struct SizedChannel {
  std::string name;
  std::string out_port;  // "producer.port", the key of synth.yaml's fifo_depths
  std::size_t depth_given = 0;          // as built in the recorded run
  std::size_t depth_needed = 0;         // the sizing's answer
  std::size_t high_water_seen = 0;      // in the recorded (real) run
  std::size_t high_water_unbounded = 0;  // in the replay with unbounded channels
};

struct FifoSizing {
  bool sized = false;  // false: the record deadlocks even unbounded (message says where)
  std::uint64_t unbounded_makespan_ns = 0;
  std::uint64_t sized_makespan_ns = 0;
  std::uint64_t given_makespan_ns = 0;  // replay at the depths as built (0 if it deadlocks)
  bool given_deadlocks = false;
  std::size_t replays = 0;
  int passes = 0;
  std::vector<SizedChannel> channels;
  std::string message;

  std::vector<std::size_t> depths() const;  // depth_needed, per channel, in record order
  const SizedChannel& channel(const std::string& name) const;
  std::string to_text() const;  // the table: channel, depth given, depth needed, max occupancy seen
};

FifoSizing size_fifos(const ServiceRecord& record, const FifoSizingOptions& options = {});

}  // namespace mcpl
