#include "mcpl/runtime/balance.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "mcpl/runtime/fifo_sizing.hpp"

namespace mcpl {

std::string to_string(BalanceModel m) { return m == BalanceModel::desktop ? "desktop" : "dataflow"; }

BalanceModel parse_balance_model(const std::string& s) {
  if (s == "desktop") return BalanceModel::desktop;
  if (s == "dataflow") return BalanceModel::dataflow;
  throw std::invalid_argument("unknown balance model '" + s + "' (desktop or dataflow)");
}

std::string stage_of(const std::string& name, const std::vector<BalanceStage>& stages) {
  for (const BalanceStage& s : stages) {
    if (name == s.name) return s.name;
    if (name.size() <= s.name.size() + 1 || name.compare(0, s.name.size(), s.name) != 0 || name[s.name.size()] != '/') continue;
    const std::string rest = name.substr(s.name.size() + 1);
    const bool numbered = std::all_of(rest.begin(), rest.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
    if (numbered || rest == "distribute" || rest == "collect") return s.name;
  }
  return {};
}

namespace {

std::string fmt(double x, int prec = 1) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", prec, x);
  return b;
}
std::string signed_pct(double x) { return (x >= 0 ? "+" : "") + fmt(100.0 * x) + "%"; }

std::string hex(std::uint64_t h) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

// The replicas the measured run was built with, per stage.
std::size_t replicas_in(const Replicas& r, const std::string& stage) {
  const auto it = r.find(stage);
  return it == r.end() ? 1 : it->second;
}

// The dataflow model's view of a record: its replay with unbounded channels (balancing matches
// rates; what shallow FIFOs cost on top, stalls where equal rates jitter, is FIFO sizing's to
// find with the balanced design), the units' loads and their work on the critical path.
void evaluate_record(const ServiceRecord& rec, int iterations, const Replicas& replicas, const std::vector<BalanceStage>& stages,
                     bool dataflow, BalancePoint& pt) {
  if (rec.truncated) throw std::runtime_error("the service record reached its cap; the dataflow model needs the whole run (raise the op cap)");
  const std::vector<std::size_t> depths(rec.channels.size(), kUnboundedDepth);
  const ReplayResult rr = replay(rec, depths, dataflow);
  if (rr.deadlocked) throw std::runtime_error("the replay of the run with unbounded channels deadlocked:\n" + rr.message);
  const double makespan = static_cast<double>(std::max<std::uint64_t>(1, rr.makespan_ns));
  pt.dataflow_ms_per_iteration = makespan / 1e6 / std::max(1, iterations);
  if (!dataflow) return;
  std::map<std::string, UnitLoad> units;
  for (std::size_t i = 0; i < rec.processes.size(); ++i) {
    double work = static_cast<double>(i < rec.tail_ns.size() ? rec.tail_ns[i] : 0);
    for (const auto& op : rec.ops[i]) work += static_cast<double>(op.work_ns);
    const std::string stage = stage_of(rec.processes[i], stages);
    const std::string unit = stage.empty() ? rec.processes[i] : stage;
    UnitLoad& u = units[unit];
    u.unit = unit;
    u.stage = stage;
    u.replicas = stage.empty() ? 1 : replicas_in(replicas, stage);
    u.load = std::max(u.load, work / makespan);
    u.work += work;
    u.critical = u.critical.value_or(0.0) + static_cast<double>(rr.critical_ns[i]) / makespan;
  }
  for (auto& [n, u] : units) pt.loads.push_back(u);
}

// Orders the loads and names the bottleneck.
void rank(BalancePoint& pt, const std::vector<BalanceStage>& stages) {
  std::stable_sort(pt.loads.begin(), pt.loads.end(), [](const UnitLoad& a, const UnitLoad& b) { return a.load > b.load; });
  if (pt.bottleneck.empty() && !pt.loads.empty()) {
    // The dataflow model: the unit with the most work on the critical path.
    const UnitLoad* best = &pt.loads.front();
    for (const UnitLoad& u : pt.loads)
      if (u.critical.value_or(0) > best->critical.value_or(0)) best = &u;
    pt.bottleneck = best->unit;
  }
  // A stage that is one process (k == 1, or a numbered single core) reports its own name.
  if (const std::string s = stage_of(pt.bottleneck, stages); !s.empty()) pt.bottleneck = s;
}

BalancePoint evaluate(const BalanceRun& br, const Replicas& replicas, const std::vector<BalanceStage>& stages, const BalanceOptions& o) {
  BalancePoint pt;
  pt.replicas = replicas;
  pt.wall_ms_per_iteration = br.wall_ms_per_iteration;
  const bool dataflow = o.model == BalanceModel::dataflow;
  if (br.run.service) evaluate_record(*br.run.service, br.iterations, replicas, stages, dataflow, pt);
  else if (dataflow) throw std::runtime_error("the dataflow model needs each run's service record (the measure did not record it)");
  if (o.model == BalanceModel::desktop) {
    const ProfileReport rep = analyse(br.run.profile, nullptr, o.analysis);
    for (const UnitReport& u : rep.units) {
      const std::string stage = stage_of(u.name, stages);
      pt.loads.push_back({u.name, stage, stage.empty() ? u.replicas : replicas_in(replicas, stage), u.load, u.work_ns, std::nullopt});
    }
    pt.bottleneck = rep.bottleneck.found ? rep.bottleneck.unit : std::string();
    pt.ms_per_iteration = pt.wall_ms_per_iteration;
  } else {
    pt.ms_per_iteration = *pt.dataflow_ms_per_iteration;
  }
  rank(pt, stages);
  return pt;
}

std::size_t cap_of(const std::map<std::string, std::size_t>& m, const std::string& kind) {
  const auto it = m.find(kind);
  return it == m.end() ? 1024 : it->second;
}

std::string describe(const BalancePoint& p) {
  std::string s = fmt(p.ms_per_iteration) + " ms/iteration" + (p.predicted ? " predicted" : "");
  if (p.dataflow_ms_per_iteration && std::abs(*p.dataflow_ms_per_iteration - p.ms_per_iteration) > 1e-12)
    s += " (dataflow " + fmt(*p.dataflow_ms_per_iteration) + " ms)";
  else if (p.dataflow_ms_per_iteration && !p.predicted)
    s += " (desktop " + fmt(p.wall_ms_per_iteration) + " ms)";
  return s + ", bottleneck '" + p.bottleneck + "'";
}

// The busiest units of a point: "  load  unit (replicas)".
std::string loads_text(const BalancePoint& p, std::size_t n = 5) {
  std::ostringstream o;
  const bool critical = !p.loads.empty() && p.loads.front().critical.has_value();
  std::vector<const UnitLoad*> shown;
  for (const UnitLoad& u : p.loads) shown.push_back(&u);
  if (critical)  // most work on the critical path first: what bounds the run
    std::stable_sort(shown.begin(), shown.end(), [](const UnitLoad* a, const UnitLoad* b) { return *a->critical > *b->critical; });
  o << (critical ? "  units by work on the critical path (critical: its share of the makespan; load: the share its busiest "
                   "member works):\n  critical    load  unit\n"
                 : "  busiest units (load: the share of the run its busiest member works):\n");
  for (std::size_t i = 0; i < std::min(n, shown.size()); ++i) {
    const UnitLoad& u = *shown[i];
    o << "  ";
    if (critical) o << std::setw(7) << fmt(100.0 * *u.critical) << "% ";
    o << std::setw(6) << fmt(100.0 * u.load) << "%  " << u.unit;
    if (!u.stage.empty()) o << " (" << u.replicas << (u.replicas == 1 ? " replica" : " replicas") << ")";
    o << "\n";
  }
  return o.str();
}

}  // namespace

BalanceResult balance(const std::vector<BalanceStage>& stages, const BalanceMeasure& measure, const BalanceOptions& o,
                      const std::function<void(const std::string&)>& progress) {
  if (stages.empty()) throw std::invalid_argument("balance: the graph has no replicable stage");
  if (!(o.min_gain >= 0) || !std::isfinite(o.min_gain)) throw std::invalid_argument("balance: min_gain must be a finite share >= 0");
  if (o.target_ms && !(*o.target_ms > 0)) throw std::invalid_argument("balance: the target must be a positive time");
  const bool record = o.model == BalanceModel::dataflow;
  BalanceResult res;
  res.model = o.model;
  res.min_gain = o.min_gain;
  res.repeat = std::max(1, o.repeat);
  res.target_ms = o.target_ms;
  res.stages = stages;
  Replicas current;
  std::map<std::string, std::string> kind_of;
  for (const BalanceStage& s : stages) {
    if (s.replicas < 1) throw std::invalid_argument("balance: stage '" + s.name + "' has no replica");
    current[s.name] = s.replicas;
    kind_of[s.name] = s.kind;
  }
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };

  // A design measured `repeat` times: its fastest run (noise on a shared machine only ever
  // slows a run down). Every run's results must agree.
  std::optional<std::uint64_t> hash;
  std::optional<ServiceRecord> base_record;  // the dataflow model: the starting point's, every prediction's source
  int base_iterations = 1;
  auto measured = [&](const Replicas& reps, const std::string& what, bool keep_record) {
    std::optional<BalancePoint> best;
    for (int k = 0; k < std::max(1, o.repeat); ++k) {
      BalanceRun br = measure(reps, record);
      ++res.runs;
      if (hash && br.output_hash != *hash)
        throw std::runtime_error(what + " changed the results (output hash " + hex(*hash) + " -> " + hex(br.output_hash) +
                                 "): a replicated stage is not a per-token map, or the graph is not deterministic");
      hash = br.output_hash;
      BalancePoint pt = evaluate(br, reps, stages, o);
      if (!best || pt.ms_per_iteration < best->ms_per_iteration) {
        best = std::move(pt);
        if (keep_record && br.run.service) {
          base_record = std::move(*br.run.service);
          base_iterations = br.iterations;
        }
      }
    }
    return *best;
  };
  // The dataflow model: a design's point predicted from the starting point's record, each
  // stage whose count differs rewritten for its new count.
  auto predicted = [&](const Replicas& reps, const std::string& what) {
    ServiceRecord rec = *base_record;
    try {
      for (const BalanceStage& st : stages) {
        const std::size_t from = replicas_in(res.initial.replicas, st.name), to = replicas_in(reps, st.name);
        if (from != to) rec = with_replicas(rec, st.name, st.shape, to);
      }
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("cannot predict " + what + " from the record: " + e.what());
    }
    BalancePoint pt;
    pt.replicas = reps;
    pt.predicted = true;
    evaluate_record(rec, base_iterations, reps, stages, true, pt);
    pt.ms_per_iteration = *pt.dataflow_ms_per_iteration;
    rank(pt, stages);
    return pt;
  };
  const bool predict = o.model == BalanceModel::dataflow;
  res.initial = measured(current, "running the design again", predict);
  res.output_hash = *hash;
  BalancePoint cur = res.initial;
  say("start: " + describe(cur) + (predict ? "; every trial is predicted from this run's record" : ""));

  int trial = 0;
  for (;;) {
    if (o.target_ms && cur.ms_per_iteration <= *o.target_ms) {
      res.stop_reason = "target met: " + fmt(cur.ms_per_iteration) + " ms <= " + fmt(*o.target_ms) + " ms per iteration";
      break;
    }
    if (static_cast<std::size_t>(trial) >= o.max_runs) {
      res.stop_reason = "trial limit reached (" + std::to_string(o.max_runs) + " trials)";
      break;
    }
    // The budget left to a stage: its per-stage cap, and what its kind's total leaves.
    auto cap_for = [&](const Replicas& reps, const std::string& stage) {
      const std::string& kind = kind_of[stage];
      std::size_t used = 0;
      for (const auto& [n, r] : reps)
        if (kind_of[n] == kind) used += r;
      const std::size_t total = cap_of(o.budget.total, kind);
      return std::min(cap_of(o.budget.per_stage, kind), replicas_in(reps, stage) + (total > used ? total - used : 0));
    };
    // The bottleneck group: the bottleneck and every unit within `tie` of its load. Units that
    // share the bottleneck's load bound the run together (parallel branches of one iteration),
    // so replicating one of them alone cannot help: they are replicated together.
    // The dataflow model ranks by work on the critical path: the replicable stage with the most
    // (the bottleneck itself when it is one). The desktop model: analyse()'s bottleneck.
    const UnitLoad* top = nullptr;
    for (const UnitLoad& u : cur.loads)
      if (u.unit == cur.bottleneck) top = &u;
    if (o.model == BalanceModel::dataflow) {
      const UnitLoad* best = nullptr;
      for (const UnitLoad& u : cur.loads)
        if (!u.stage.empty() && (!best || u.critical.value_or(0) > best->critical.value_or(0))) best = &u;
      if (best && best->critical.value_or(0) > 0) top = best;
    }
    if (!top && !cur.loads.empty()) top = &cur.loads.front();
    std::vector<const UnitLoad*> group;
    double next_load = 0, group_work = 0, all_work = 0;
    for (const UnitLoad& u : cur.loads) {
      all_work += u.work;
      if (top && (&u == top || u.load >= (1.0 - o.tie) * top->load)) {
        group.push_back(&u);
        group_work += u.work;
      } else {
        next_load = std::max(next_load, u.load);
      }
    }
    // A group holding nearly all the work is the whole graph: the design is balanced, and
    // replicating it all would be scaling, which only a target asks for.
    if (group.size() > 1 && !o.target_ms && all_work > 0 && group_work >= 0.9 * all_work) {
      res.stop_reason = "balanced: the " + std::to_string(group.size()) + " busiest units have loads within " + fmt(100.0 * o.tie, 0) +
                        "% of each other and do " + fmt(100.0 * group_work / all_work, 0) +
                        "% of the work; replicating them all is scaling, not balancing (give a target to scale)";
      break;
    }
    // The replicas a stage should go to: desktop one more; dataflow enough to bring its load
    // down to `below`, at least one more; within its budget.
    // The stages at their replica budget, as data: the messages are written from it, never read back.
    struct AtBudget {
      std::string stage;
      std::size_t replicas;
      std::string label() const { return stage + " (" + std::to_string(replicas) + ")"; }
    };
    std::vector<AtBudget> at_budget;
    const auto note_at_budget = [&at_budget](const std::string& stage, std::size_t replicas) {
      for (const AtBudget& a : at_budget)
        if (a.stage == stage) return;
      at_budget.push_back({stage, replicas});
    };
    auto step_for = [&](const UnitLoad& u, double below, const Replicas& reps) -> std::size_t {
      const std::size_t k = replicas_in(reps, u.stage), cap = cap_for(reps, u.stage);
      if (k >= cap) return 0;
      std::size_t to = k + 1;
      // Loads within `tie` of each other count as level (as for the group), so a stage measured
      // at 3.04 times the next goes to 3 replicas, not 4: overshooting would make the others
      // the bottleneck and the next step scale them.
      if (o.model == BalanceModel::dataflow && below > 0)
        to = std::max(to, static_cast<std::size_t>(std::ceil(static_cast<double>(k) * u.load / below / (1.0 + o.tie) - 1e-9)));
      return std::min(to, cap);
    };
    std::vector<std::vector<StageChange>> moves;
    {
      std::vector<StageChange> joint;
      Replicas after = cur.replicas;
      for (const UnitLoad* u : group) {
        if (u->stage.empty()) continue;
        const std::size_t to = step_for(*u, next_load, after);
        if (to == 0) {
          note_at_budget(u->stage, replicas_in(cur.replicas, u->stage));
          continue;
        }
        joint.push_back({u->stage, replicas_in(cur.replicas, u->stage), to});
        after[u->stage] = to;
      }
      if (joint.size() > 1) moves.push_back(joint);
    }
    // Then single stages, the top first, then by work on the critical path (dataflow), by load.
    std::vector<const UnitLoad*> rest, order;
    for (const UnitLoad& u : cur.loads)
      if (!u.stage.empty() && &u != top && u.load > 0) rest.push_back(&u);
    std::stable_sort(rest.begin(), rest.end(),
                     [](const UnitLoad* a, const UnitLoad* b) { return a->critical.value_or(0) > b->critical.value_or(0); });
    if (top && !top->stage.empty()) order.push_back(top);
    order.insert(order.end(), rest.begin(), rest.end());
    for (const UnitLoad* u : order) {
      if (moves.size() >= o.candidates) break;
      double below = 0;
      for (const UnitLoad& w : cur.loads)
        if (&w != u) {
          below = w.load;
          break;
        }
      const std::size_t to = step_for(*u, below, cur.replicas);
      if (to == 0) {
        note_at_budget(u->stage, replicas_in(cur.replicas, u->stage));
        continue;
      }
      moves.push_back({{u->stage, replicas_in(cur.replicas, u->stage), to}});
    }
    if (moves.empty()) {
      res.stop_reason = at_budget.empty() ? "nothing left to replicate: no replicable stage does any work"
                                          : "budget spent: the stages worth replicating are at their budget";
      for (std::size_t i = 0; i < at_budget.size(); ++i) res.stop_reason += (i ? ", " : ": ") + at_budget[i].label();
      break;
    }
    bool kept = false;
    std::string tried;
    for (const auto& move : moves) {
      if (static_cast<std::size_t>(trial) >= o.max_runs) break;
      Replicas next = cur.replicas;
      for (const StageChange& c : move) next[c.stage] = c.to;
      ++trial;
      BalanceStep st;
      st.trial = trial;
      st.changes = move;
      st.point = predict ? predicted(next, "replicating " + st.label()) : measured(next, "replicating " + st.label(), false);
      st.gain = (cur.ms_per_iteration - st.point.ms_per_iteration) / cur.ms_per_iteration;
      st.accepted = st.gain >= o.min_gain;
      st.note = st.accepted ? "kept" : "dropped: gain " + signed_pct(st.gain) + " < " + fmt(100.0 * o.min_gain) + "%";
      say("trial " + std::to_string(trial) + ": " + st.label() + ": " + describe(st.point) + ", " + signed_pct(-st.gain) + " time, " +
          (st.accepted ? "kept" : "dropped"));
      tried += (tried.empty() ? "" : ", ") + st.label() + " " + signed_pct(-st.gain);
      res.steps.push_back(st);
      if (st.accepted) {
        cur = st.point;
        kept = true;
        break;
      }
    }
    if (!kept) {
      if (static_cast<std::size_t>(trial) >= o.max_runs) {
        res.stop_reason = "trial limit reached (" + std::to_string(o.max_runs) + " trials)";
        break;
      }
      const std::string bn_stage = stage_of(cur.bottleneck, stages);
      bool bn_at_budget = false;
      for (const AtBudget& a : at_budget) bn_at_budget = bn_at_budget || (!bn_stage.empty() && a.stage == bn_stage);
      res.stop_reason = bn_at_budget ? "budget spent: the bottleneck '" + bn_stage + "' is at its budget; other steps do not help: "
                                     : "no step helps: ";
      res.stop_reason += tried + " (a step must save " + fmt(100.0 * o.min_gain) + "%)";
      if (!cur.bottleneck.empty() && bn_stage.empty()) res.stop_reason += "; the bottleneck '" + cur.bottleneck + "' is not a replicable stage";
      if (!bn_at_budget)
        for (std::size_t i = 0; i < at_budget.size(); ++i) res.stop_reason += (i ? ", " : "; at their budget: ") + at_budget[i].label();
      break;
    }
  }
  res.final = cur;
  say("stop: " + res.stop_reason);
  // The prediction decided; a real run of the balanced design confirms its results (the same
  // output hash, or balance() throws) and measures its time.
  if (predict && res.final.replicas != res.initial.replicas) {
    res.confirmed = measured(res.final.replicas, "the balanced design", false);
    say("confirmed: the balanced design ran: " + describe(*res.confirmed) + " (predicted " + fmt(res.final.ms_per_iteration) +
        " ms), the same output hash");
  }
  return res;
}

std::string BalanceStep::label() const {
  std::string s;
  for (const auto& c : changes) s += (s.empty() ? "" : " + ") + c.stage + " " + std::to_string(c.from) + "->" + std::to_string(c.to);
  return s;
}

std::map<std::string, std::pair<std::size_t, std::size_t>> BalanceResult::changes() const {
  std::map<std::string, std::pair<std::size_t, std::size_t>> out;
  for (const BalanceStage& s : stages) {
    const std::size_t to = replicas_in(final.replicas, s.name);
    if (to != s.replicas) out[s.name] = {s.replicas, to};
  }
  return out;
}

std::string BalanceResult::to_text() const {
  std::ostringstream o;
  o << "model: " << to_string(model)
    << (model == BalanceModel::dataflow ? " (every process its own processor, as on the FPGA: the starting design's service record "
                                          "replayed with unbounded channels; each trial predicted by rewriting that record for "
                                          "its replicas; the balanced design run to confirm)\n"
                                        : " (wall time on this machine's threads, a run per trial)\n");
  o << "a step is kept if it saves at least " << fmt(100.0 * min_gain) << "% of the time per iteration";
  if (repeat > 1) o << "; each run is made " << repeat << " times, its fastest counts";
  if (target_ms) o << "; target " << fmt(*target_ms) << " ms per iteration";
  o << "\n\nstart: " << describe(initial) << "\n";
  o << loads_text(initial) << "\n";
  std::size_t w = 5;
  for (const auto& s : steps)
    for (const auto& c : s.changes) w = std::max(w, c.stage.size());
  o << std::left << std::setw(6) << "trial" << std::setw(static_cast<int>(w) + 2) << "stage" << std::setw(11) << "replicas"
    << std::right << std::setw(10) << "ms/iter" << std::setw(10) << "desktop" << std::setw(10) << "dataflow" << std::setw(9) << "change"
    << "  " << std::left << std::setw(6) << "kept" << "bottleneck after\n";
  for (const auto& s : steps) {
    for (std::size_t i = 0; i < s.changes.size(); ++i) {
      const StageChange& c = s.changes[i];
      o << std::left << std::setw(6) << (i == 0 ? std::to_string(s.trial) : std::string()) << std::setw(static_cast<int>(w) + 2) << c.stage
        << std::setw(11) << (std::to_string(c.from) + " -> " + std::to_string(c.to));
      if (i + 1 < s.changes.size()) {
        o << "\n";
        continue;
      }
      o << std::right << std::setw(10) << fmt(s.point.ms_per_iteration) << std::setw(10)
        << (s.point.predicted ? std::string("-") : fmt(s.point.wall_ms_per_iteration))
        << std::setw(10) << (s.point.dataflow_ms_per_iteration ? fmt(*s.point.dataflow_ms_per_iteration) : std::string("-"))
        << std::setw(9) << signed_pct(-s.gain) << "  " << std::left << std::setw(6) << (s.accepted ? "yes" : "no") << s.point.bottleneck << "\n";
    }
  }
  if (steps.empty()) o << "(no trial)\n";
  o << "\nstop: " << stop_reason << "\n";
  o << "balanced: " << describe(final) << "; " << fmt(initial.ms_per_iteration) << " -> " << fmt(final.ms_per_iteration)
    << " ms per iteration (" << fmt(initial.ms_per_iteration / std::max(1e-12, final.ms_per_iteration), 2) << "x)\n";
  o << loads_text(final);
  const auto ch = changes();
  if (ch.empty()) o << "no stage changed\n";
  for (const auto& [n, fr] : ch) o << "  " << n << ": " << fr.first << " -> " << fr.second << " replicas\n";
  if (confirmed)
    o << "confirmed: the balanced design ran at " << fmt(confirmed->ms_per_iteration) << " ms per iteration (predicted "
      << fmt(final.ms_per_iteration) << " ms; desktop " << fmt(confirmed->wall_ms_per_iteration) << " ms), "
      << fmt(initial.ms_per_iteration / std::max(1e-12, confirmed->ms_per_iteration), 2) << "x the start\n";
  o << "output hash " << hex(output_hash) << " in every run (" << runs << (runs == 1 ? " run" : " runs")
    << "): the results did not change\n";
  return o.str();
}

std::string BalanceResult::to_json() const {
  using nlohmann::json;
  auto point = [](const BalancePoint& p) {
    json j{{"ms_per_iteration", p.ms_per_iteration}, {"predicted", p.predicted}, {"bottleneck", p.bottleneck}};
    j["wall_ms_per_iteration"] = p.predicted ? json(nullptr) : json(p.wall_ms_per_iteration);
    j["dataflow_ms_per_iteration"] = p.dataflow_ms_per_iteration ? json(*p.dataflow_ms_per_iteration) : json(nullptr);
    j["replicas"] = p.replicas;
    json loads = json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(p.loads.size(), 10); ++i)
      loads.push_back({{"unit", p.loads[i].unit},
                       {"stage", p.loads[i].stage},
                       {"replicas", p.loads[i].replicas},
                       {"load", p.loads[i].load},
                       {"critical", p.loads[i].critical ? json(*p.loads[i].critical) : json(nullptr)}});
    j["top_loads"] = loads;
    return j;
  };
  json j;
  j["schema"] = "mcpl.balance/1";
  j["model"] = to_string(model);
  j["min_gain"] = min_gain;
  j["repeat"] = repeat;
  j["target_ms"] = target_ms ? json(*target_ms) : json(nullptr);
  j["initial"] = point(initial);
  j["final"] = point(final);
  j["confirmed"] = confirmed ? point(*confirmed) : json(nullptr);
  j["runs"] = runs;
  json st = json::array();
  for (const auto& s : steps)
  {
    json changes = json::array();
    for (const auto& c : s.changes) changes.push_back({{"stage", c.stage}, {"from", c.from}, {"to", c.to}});
    st.push_back({{"trial", s.trial}, {"changes", changes}, {"accepted", s.accepted}, {"gain", s.gain}, {"note", s.note},
                  {"point", point(s.point)}});
  }
  j["steps"] = st;
  json ch = json::object();
  for (const auto& [n, fr] : changes()) ch[n] = {{"from", fr.first}, {"to", fr.second}};
  j["changes"] = ch;
  j["stop_reason"] = stop_reason;
  j["output_hash"] = hex(output_hash);
  j["speedup"] = initial.ms_per_iteration / std::max(1e-12, final.ms_per_iteration);
  j["confirmed_speedup"] = confirmed ? json(initial.ms_per_iteration / std::max(1e-12, confirmed->ms_per_iteration)) : json(nullptr);
  return j.dump(2) + "\n";
}

}  // namespace mcpl
