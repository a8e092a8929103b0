#pragma once
// What a run measured. Always collected (the counters cost one clock read per channel
// operation); the trace (slices and occupancy samples over time) only when asked for.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "mcpl/runtime/group.hpp"

namespace mcpl {

struct ChannelProfile {
  std::string name;      // "producer.port -> consumer.port"
  std::string producer;  // process names
  std::string consumer;
  std::string type;
  std::size_t depth = 0;          // at the end of the run
  std::size_t initial_depth = 0;  // as built (differs when the run grew it)
  std::uint64_t tokens = 0;
  std::size_t high_water = 0;
  double mean_occupancy = 0;  // time-weighted over the run
  double full_wait_ns = 0;    // producer parked because the channel was full
  double empty_wait_ns = 0;   // consumer parked because the channel was empty
  std::uint64_t full_waits = 0, empty_waits = 0;
  double full_share = 0;   // full_wait_ns / wall
  double empty_share = 0;  // empty_wait_ns / wall
};

struct ProcessProfile {
  std::string name;
  std::string kind;
  std::string cluster;     // the graph's cluster of it (Graph::cluster_of), or empty
  double work_ns = 0;      // running its body
  double wait_in_ns = 0;   // parked on an empty input
  double wait_out_ns = 0;  // parked on a full output
  double ready_ns = 0;     // woken, waiting for a thread
  std::uint64_t slices = 0;
  double work_share = 0, wait_in_share = 0, wait_out_share = 0;  // of wall time
};

struct Profile {
  std::string graph;
  std::string executor;
  int threads = 1;
  double wall_ns = 0;
  std::vector<ChannelProfile> channels;
  std::vector<ProcessProfile> processes;
  std::vector<ProcessGroup> groups;  // the graph's replicated stages

  const ChannelProfile& channel(const std::string& name) const;
  const ProcessProfile& process(const std::string& name) const;

  void write_json(std::ostream& os) const;
  std::string to_json() const;
  // Human-readable tables.
  std::string to_text() const;
  // Graphviz: processes as boxes, channels as edges coloured by stall (red: producer blocked
  // on full, i.e. backpressure; blue: consumer starved on empty), labelled with occupancy.
  // By default each cluster (a message stream) is a box of its own and each replicated stage
  // one node marked with its replica count, the channels between two nodes merged; full: every
  // process and channel in one flat layout.
  std::string to_dot(bool full = false) const;
};

// Chrome trace event format (Perfetto and chrome://tracing open it): one thread track per
// process with its working and waiting slices, one counter track per channel with its
// occupancy at every scheduling event.
struct Trace {
  // Times in nanoseconds since the start of the run.
  struct Slice {
    int process;
    std::uint64_t begin_ns, end_ns;
    int kind;  // 0 work, 1 wait on input, 2 wait on output
    int channel;
  };
  struct Counter {
    int channel;
    std::uint64_t at_ns;
    std::uint32_t occupancy;
  };
  std::vector<std::string> process_names;
  std::vector<std::string> channel_names;
  std::vector<Slice> slices;
  std::vector<Counter> counters;
  bool truncated = false;
  std::size_t cap = 0;

  void write_chrome(std::ostream& os) const;
};

// RunOptions::record_service: what each process did, in order — work for `work_ns`, then one
// operation on one channel — the input of the trace-driven FIFO sizing (fifo_sizing.hpp).
// Failed non-blocking operations (a read_nb on empty, a write_nb on full) and yields are not
// operations; a read that returns end-of-stream is.
struct ServiceRecord {
  enum class OpKind : std::uint8_t { read = 0, write = 1, read_end = 2 };
  struct Op {
    std::uint64_t work_ns = 0;  // body running since the previous operation (or the start)
    std::int32_t channel = -1;  // index into channels
    OpKind kind = OpKind::read;
  };
  struct ChannelInfo {
    std::string name;      // "producer.port -> consumer.port"
    std::string out_port;  // "producer.port"
    int producer = -1, consumer = -1;  // indices into processes
    std::size_t depth = 0;       // as built
    std::size_t high_water = 0;  // largest occupancy seen in the recorded run
  };
  // Process::declare_counts: what a firing did, attached to the operation after it.
  struct Counted {
    std::uint32_t op = 0;  // index into the process's ops
    std::array<std::uint32_t, 4> n{};
  };
  std::vector<std::string> processes;
  std::vector<std::string> kinds;  // per process, Process::kind()
  std::vector<ChannelInfo> channels;
  std::vector<std::vector<Op>> ops;       // per process, in order
  std::vector<std::vector<Counted>> counts;  // per process, by op (empty when it declared none)
  std::vector<std::uint64_t> tail_ns;     // per process: work after its last operation
  bool truncated = false;  // the op cap was reached: the record is a prefix, not replayable
  bool completed = true;   // the recorded run completed (did not deadlock)
};

}  // namespace mcpl
