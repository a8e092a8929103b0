#pragma once
// Reading a profile as a hardware designer would: which channel is full, which process starves,
// and the bottleneck — the process (or replicated stage) whose speed-up would shorten the run
// most — with the evidence for it: the full channels before it (producers blocked on output
// behind it) and the empty channels after it (consumers starved). Generic over any graph; see
// docs/profiling.md for the criterion and the JSON schema ("mcpl.profile_report/2").
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/runtime/profile.hpp"

namespace mcpl {

// A claim about a graph's critical path, stated by whoever built the graph (the runtime knows
// no kinds of its own): "the processes of `kind` are the bottleneck", with where it comes from.
// graphs/pose states the first paper's for NBP (its raster cores).
struct BottleneckClaim {
  std::string kind;
  std::string source;  // e.g. "the first paper, Section 5.2: the raster cores are the critical path of NBP"
};

struct AnalysisOptions {
  // A channel is evidence of backpressure (FULL) when its producer's stall on it is at least
  // this share of the run and larger than its consumer's stall (and the other way round for
  // starvation, EMPTY).
  double evidence_share = 0.25;
  // A unit whose replicas wait on output for at least this share of the run is held back by
  // what follows it, so it is not a bottleneck candidate.
  double blocked_share = 0.5;
  // A claim to check against the run, if any.
  std::optional<BottleneckClaim> claim;
};

struct ChannelReport {
  std::string name, producer, consumer, type;
  std::string producer_unit, consumer_unit;  // the units (stages) of its ends
  std::size_t depth = 0, initial_depth = 0;
  std::uint64_t tokens = 0;
  std::size_t high_water = 0;
  double mean_occupancy = 0;
  double mean_fill = 0;              // mean_occupancy / depth
  double full_share = 0;             // producer parked on FULL, share of the run
  double empty_share = 0;            // consumer parked on EMPTY, share of the run
  double producer_stall_ns = 0;      // = full_wait_ns
  double consumer_stall_ns = 0;      // = empty_wait_ns
  // From the trace's occupancy samples (absent without a trace): share of the run the channel
  // held `depth` tokens, and held none.
  std::optional<double> time_at_depth_share, time_empty_share;
  std::string state;  // "full", "empty" or "" (by AnalysisOptions::evidence_share)
};

struct ProcessReport {
  std::string name, kind, unit;
  double work_ns = 0;
  double work_share = 0, wait_in_share = 0, wait_out_share = 0, ready_share = 0;
};

// A process on its own, or a replicated stage: "name/0".."name/k-1" (with "name/distribute" and
// "name/collect" when replicate() made it) grouped under "name".
struct UnitReport {
  std::string name, kind;
  std::size_t replicas = 1;          // 1 for a plain process
  std::vector<std::string> members;  // process names, replicas first, then distribute/collect
  // Means over the replicas (the distribute and collect glue excluded).
  double work_share = 0, wait_in_share = 0, wait_out_share = 0, ready_share = 0;
  double work_ns = 0;                // all members' work
  std::size_t parallelism = 1;       // min(replicas, threads)
  // The share of the run the unit needs at its parallelism: replicas' work / parallelism / wall
  // (a plain process: its work share), or a glue member's work share if larger.
  double load = 0;
  bool candidate = false;            // not mostly blocked on output
};

struct KindReport {
  std::string kind;
  std::size_t processes = 0;
  double work_ns = 0;
  double work_fraction = 0;  // of all processes' work
};

struct EvidenceLink {
  std::string channel, producer, consumer;  // producer and consumer units
  double share = 0;                         // full_share upstream, empty_share downstream
  int hop = 1;                              // 1: touches the bottleneck, 2: one further, ...
};

struct Bottleneck {
  bool found = false;
  std::string unit, kind;
  std::size_t replicas = 1;
  double load = 0, work_share = 0, wait_in_share = 0, wait_out_share = 0, ready_share = 0;
  std::vector<EvidenceLink> upstream;    // full channels before it
  std::vector<EvidenceLink> downstream;  // empty channels after it
  std::string runner_up;                 // the candidate with the next largest load
  double runner_up_load = 0;
  bool cpu_bound = false;                // the threads were busy >= 90% of the run
  // The kind of process that did the most work, and its share of all work: in a CPU-bound run
  // the kind-wide answer (speeding up every process of a kind s times shortens the run by about
  // work_fraction * (1 - 1/s)).
  std::string dominant_kind;
  double dominant_kind_work_fraction = 0;
};

// The claim of AnalysisOptions, judged on the run.
struct ClaimReport {
  bool stated = false;      // a claim was given
  std::string kind, source;
  bool applicable = false;  // the graph has processes of the claimed kind
  bool holds = false;       // the bottleneck's kind is the claimed one
  double work_fraction = 0; // the claimed kind's share of all the work
  std::string statement;
};

struct ProfileReport {
  std::string graph, executor;
  int threads = 1;
  double wall_ns = 0;
  double work_ns = 0;           // all processes' work
  double cpu_utilisation = 0;   // work_ns / (threads * wall_ns)
  bool trace_used = false, trace_truncated = false;
  // The CPU time the operating system gave the run (its caller measures it, e.g. getrusage);
  // absent when unknown. Much less than work_ns means other programs took the cores: every
  // process's work then includes time its thread was preempted.
  std::optional<double> process_cpu_ns;
  AnalysisOptions options;
  std::vector<ChannelReport> channels;
  std::vector<ProcessReport> processes;
  std::vector<UnitReport> units;  // sorted by load, largest first
  std::vector<KindReport> kinds;  // sorted by work, largest first
  Bottleneck bottleneck;
  ClaimReport claim;

  std::string to_text() const;
  std::string to_json() const;  // schema "mcpl.profile_report/2"
};

ProfileReport analyse(const Profile& profile, const Trace* trace = nullptr, const AnalysisOptions& options = {});

// Occupancy over time of the `n` busiest channels (largest mean occupancy relative to depth,
// then most time full), one small chart each: time in ms, occupancy sampled at every scheduling
// event (its range per pixel shaded, its time-weighted mean drawn), the depth as a dashed line.
// A hand-written SVG document.
std::string occupancy_svg(const Profile& profile, const Trace& trace, std::size_t n = 6);

}  // namespace mcpl
