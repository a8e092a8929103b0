#pragma once
// Stream balancing: find the bottleneck, replicate it, and repeat until the time per iteration
// meets a target, the budget is spent, or no step helps. Generic over any graph whose
// replicable stages the caller names and can rebuild at any replica count (replicate() makes
// such stages; a stage's replicas are "name/0".."name/k-1", or "name" alone when k == 1).
//
// Two models of time, because a desktop and an FPGA disagree about what replication buys:
//   dataflow  every process its own processor, as in the hardware. The design is run once,
//             recording every process's work (RunOptions::record_service), and every decision
//             is taken on that record: the effect of a move is predicted by rewriting the record
//             for the new replica counts (record_replicas.hpp: each token's work goes to the
//             replica that would take it) and replaying it with unbounded channels
//             (fifo_sizing.hpp). Balancing matches rates; the depths that keep the balanced
//             rates are FIFO sizing's to find. A unit's load is its busiest member's work over
//             the replayed makespan; the bottleneck is the unit with the most work on the
//             replay's critical path. The balanced design is then run for real: that run
//             confirms its output hash and measures its time (BalanceResult::confirmed), it does
//             not decide. The same record always gives the same design, and a record measured on a
//             busy machine (in thread CPU time) differs from a quiet one's by a few percent of
//             each stage's work, far less than the steps it decides between.
//   desktop   the measured wall time on this machine's threads, one run per trial; the
//             bottleneck is analyse()'s. Replicas beyond the thread count cannot help here. Its
//             decisions are only as steady as the machine (run it in virtual time, with
//             RunOptions::virtual_cores, for a machine-independent answer).
// A step replicates the bottleneck stage — dataflow: the replicable stage with the most work
// on the critical path, taken to enough replicas to bring its load down to the next unit's,
// within `tie` (at least one more); desktop: analyse()'s bottleneck, one more replica. Units tied with it
// (within `tie` of its load) bound the run with it, so the first move tried replicates the
// whole tied group; then single stages (by critical-path work, then load). A move is kept if
// it shortens the time per iteration by at least min_gain; otherwise the next is tried, up to
// `candidates` per step. Each run is made `repeat` times and its fastest counts (a shared
// machine only ever slows a run). Every run must give the same output hash: replication
// changes speed, never results, and balance() throws if it does not.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mcpl/runtime/analysis.hpp"
#include "mcpl/runtime/executor.hpp"
#include "mcpl/runtime/record_replicas.hpp"

namespace mcpl {

enum class BalanceModel { desktop, dataflow };
std::string to_string(BalanceModel m);
BalanceModel parse_balance_model(const std::string& s);  // "desktop" | "dataflow"; invalid_argument otherwise

struct BalanceStage {
  std::string name;  // as the graph names it
  std::string kind;  // the budget it draws on, e.g. "raster_core"
  std::size_t replicas = 1;
  StageShape shape = StageShape::round_robin;  // how its replicas share the work (record_replicas.hpp)
};

struct BalanceBudget {
  std::map<std::string, std::size_t> per_stage;  // by kind: the most replicas one stage may have
  std::map<std::string, std::size_t> total;      // by kind: the most replicas of all its stages together
};

using Replicas = std::map<std::string, std::size_t>;  // stage name -> replicas

// One run at a replica assignment, as the caller measured it.
struct BalanceRun {
  RunResult run;                     // its profile, and the service record when asked for
  int iterations = 1;                // what the dataflow makespan is divided by
  double wall_ms_per_iteration = 0;  // e.g. the median of the per-iteration times
  std::uint64_t output_hash = 0;     // must be the same for every assignment
};
// Builds the graph with these replicas and runs it; record_service: the dataflow model needs
// the run's service record.
using BalanceMeasure = std::function<BalanceRun(const Replicas& replicas, bool record_service)>;

struct BalanceOptions {
  BalanceModel model = BalanceModel::desktop;
  BalanceBudget budget;
  std::optional<double> target_ms;  // per iteration, in the model's time
  double min_gain = 0.03;           // a step must shorten the time per iteration by this share
  std::size_t candidates = 3;       // moves tried per step before giving up
  // Units whose load is within this share of the bottleneck's are its group: replicated
  // together (a move of its own, tried first), and a group doing 90% of all the work means the
  // design is balanced (without a target, balance stops there).
  double tie = 0.1;
  std::size_t max_runs = 64;        // trials at most (the starting point not counted)
  int repeat = 1;                   // runs per measured design; its fastest counts
  AnalysisOptions analysis;
};

struct UnitLoad {
  std::string unit;
  std::string stage;  // the replicable stage it is, or empty
  std::size_t replicas = 1;
  double load = 0;    // share of the run its busiest member works (desktop: analyse()'s load)
  double work = 0;    // all its members' work, ns
  // The dataflow model: its members' work on the replay's critical path, as a share of the
  // makespan (the shares of all units add up to 1).
  std::optional<double> critical;
};

// One design: the starting point, a trial, or the confirmation run.
struct BalancePoint {
  Replicas replicas;
  bool predicted = false;       // from the starting point's record (dataflow), not run
  double ms_per_iteration = 0;  // in the model's time
  double wall_ms_per_iteration = 0;  // 0 when predicted
  std::optional<double> dataflow_ms_per_iteration;  // when the run was recorded
  std::string bottleneck;                           // the unit
  std::vector<UnitLoad> loads;                      // largest first
};

struct StageChange {
  std::string stage;
  std::size_t from = 0, to = 0;
};

struct BalanceStep {
  int trial = 0;                     // 1, 2, ... in the order run
  std::vector<StageChange> changes;  // one stage, or the bottleneck group together
  bool accepted = false;
  double gain = 0;  // (current - trial) / current
  BalancePoint point;
  std::string note;  // why kept or dropped
  std::string label() const;  // "a 1->3 + b 2->4"
};

struct BalanceResult {
  BalanceModel model = BalanceModel::desktop;
  double min_gain = 0;
  int repeat = 1;
  std::optional<double> target_ms;
  std::vector<BalanceStage> stages;  // as given
  BalancePoint initial, final;
  // The dataflow model: the balanced design as it ran (when it differs from the start).
  std::optional<BalancePoint> confirmed;
  std::vector<BalanceStep> steps;
  std::string stop_reason;
  std::uint64_t output_hash = 0;
  int runs = 0;  // of the graph, in all

  // The stages whose replicas changed: name -> (from, to).
  std::map<std::string, std::pair<std::size_t, std::size_t>> changes() const;
  std::string to_text() const;
  std::string to_json() const;  // schema "mcpl.balance/1"
};

// progress: one line per run, as it ends (may be empty).
BalanceResult balance(const std::vector<BalanceStage>& stages, const BalanceMeasure& measure, const BalanceOptions& options = {},
                      const std::function<void(const std::string&)>& progress = {});

// The stage a process or analysis unit belongs to: the stage itself, one of its numbered
// replicas, or its distribute/collect glue. Empty if none.
std::string stage_of(const std::string& name, const std::vector<BalanceStage>& stages);

}  // namespace mcpl
