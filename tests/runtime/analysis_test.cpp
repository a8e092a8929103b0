// The profile report's bottleneck analysis on graphs whose answer is known: a producer-consumer
// pair with a 3:1 rate mismatch either way, a pipeline with one slow stage, a replicated slow
// stage; the criterion on hand-made profiles (timing-free); the SVG and JSON forms.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <functional>
#include <sstream>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using std::chrono::microseconds;

RunOptions tbb2(bool trace = false) {
  RunOptions o;
  o.executor = ExecutorKind::tbb;
  o.threads = 2;
  o.trace = trace;
  return o;
}

// The timing properties are checked in virtual time on two cores (a desktop with two threads,
// simulated): every share is the graph's arithmetic, the same on a busy machine as on an idle
// one, so the checks are tight and nothing is retried or skipped.
RunOptions two_virtual_cores(bool trace = false) {
  RunOptions o;
  o.clock = ClockKind::virtual_time;
  o.virtual_cores = 2;
  o.trace = trace;
  return o;
}

void holds(const std::function<RunResult()>& make, const std::function<std::string(const RunResult&)>& check) {
  const RunResult r = make();
  ASSERT_TRUE(r.ok()) << r.deadlock->message;
  EXPECT_EQ(check(r), "");
}

RunResult pair(microseconds produce, microseconds consume, bool trace = false) {
  GraphBuilder b("pair");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("producer", 1000, produce);  // long enough that start and end are a small share
  auto& dst = b.add<Collector<>>("consumer", &got, consume);
  b.connect(src.out, dst.in, 4);
  Graph g = std::move(b).build();
  return run(g, two_virtual_cores(trace));
}

const ChannelReport& channel_of(const ProfileReport& r, const std::string& name) {
  for (const auto& c : r.channels)
    if (c.name == name) return c;
  throw std::out_of_range(name);
}
const UnitReport* unit_of(const ProfileReport& r, const std::string& name) {
  for (const auto& u : r.units)
    if (u.name == name) return &u;
  return nullptr;
}
bool lists(const std::vector<EvidenceLink>& v, const std::string& channel) {
  return std::any_of(v.begin(), v.end(), [&](const EvidenceLink& l) { return l.channel == channel; });
}
std::string shares(const ProfileReport& r) {
  std::ostringstream o;
  o << "bottleneck '" << r.bottleneck.unit << "'\n" << r.to_text();
  return o.str();
}

// Consumer three times slower: it works all the time, the producer waits on FULL 2/3 of it, and
// the report names the consumer with the full channel before it. In virtual time the shares
// are the arithmetic's: 1000 tokens, 20 us to make the first, 60 us each to consume; the
// producer writes its last, token 999, when token 995 is read (depth 4): at 20 + 60 x 995 us.
TEST(Analysis, SlowConsumerIsTheBottleneckBehindAFullChannel) {
  holds([] { return pair(microseconds(20), microseconds(60)); }, [](const RunResult& run) -> std::string {
    const ProfileReport r = analyse(run.profile);
    const auto& ch = channel_of(r, "producer.out -> consumer.in");
    const UnitReport* p = unit_of(r, "producer");
    const UnitReport* c = unit_of(r, "consumer");
    if (!p || !c) return "units missing";
    const double wall = 20 + 60 * 1000.0, producer_end = 20 + 60 * 995.0;
    const bool ok = std::abs(c->work_share - 60 * 1000.0 / wall) < 1e-12 &&
                    std::abs(p->wait_out_share - (producer_end - 20 * 1000.0) / wall) < 1e-12 && p->ready_share == 0 &&
                    std::abs(ch.full_share - p->wait_out_share) < 1e-12 && std::abs(ch.empty_share - 20 / wall) < 1e-12 &&
                    ch.state == "full" && r.bottleneck.unit == "consumer" && lists(r.bottleneck.upstream, ch.name) &&
                    r.bottleneck.downstream.empty() && !p->candidate;
    return ok ? "" : shares(r);
  });
}

// Producer three times slower: the consumer starves on EMPTY 40 us of every 60; the producer is it.
TEST(Analysis, SlowProducerIsTheBottleneckBeforeAnEmptyChannel) {
  holds([] { return pair(microseconds(60), microseconds(20)); }, [](const RunResult& run) -> std::string {
    const ProfileReport r = analyse(run.profile);
    const auto& ch = channel_of(r, "producer.out -> consumer.in");
    const UnitReport* p = unit_of(r, "producer");
    const UnitReport* c = unit_of(r, "consumer");
    if (!p || !c) return "units missing";
    const double wall = 60 * 1000.0 + 20;
    const bool ok = std::abs(p->work_share - 60 * 1000.0 / wall) < 1e-12 &&
                    std::abs(c->wait_in_share - (60 + 40 * 999.0) / wall) < 1e-12 && c->ready_share == 0 &&
                    std::abs(ch.empty_share - c->wait_in_share) < 1e-12 && ch.full_share == 0 && ch.state == "empty" &&
                    r.bottleneck.unit == "producer" && lists(r.bottleneck.downstream, ch.name) && r.bottleneck.upstream.empty();
    return ok ? "" : shares(r);
  });
}

// The same pair on the desktop's threads (the wall clock): what no load can change — the
// waits seen from both ends of the channel are the same waits, every token arrives, the
// analysis names one of the two.
TEST(Analysis, OnTheWallClockTheChannelsTwoEndsAgree) {
  GraphBuilder b("pair");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("producer", 300, microseconds(5));
  auto& dst = b.add<Collector<>>("consumer", &got, microseconds(15));
  b.connect(src.out, dst.in, 4);
  Graph g = std::move(b).build();
  const RunResult run_result = run(g, tbb2());
  ASSERT_TRUE(run_result.ok());
  EXPECT_EQ(got.size(), 300u);
  const ProfileReport r = analyse(run_result.profile);
  const auto& ch = channel_of(r, "producer.out -> consumer.in");
  EXPECT_DOUBLE_EQ(ch.full_share, run_result.profile.process("producer").wait_out_share);
  EXPECT_DOUBLE_EQ(ch.empty_share, run_result.profile.process("consumer").wait_in_share);
  EXPECT_TRUE(r.bottleneck.unit == "producer" || r.bottleneck.unit == "consumer") << r.bottleneck.unit;
}

// source -> stage1 -> stage2 -> stage3 -> stage4 -> sink, one stage 8x slower than the others:
// exactly that stage is named, the channels before it full, the ones after it empty.
class SlowStage : public testing::TestWithParam<int> {};

TEST_P(SlowStage, IsNamedWithFullChannelsBeforeAndEmptyOnesAfter) {
  const int slow = GetParam();
  auto make = [slow] {
    GraphBuilder b("pipeline");
    std::vector<std::int64_t> got;
    auto& src = b.add<Counter<>>("source", 300, microseconds(4));
    std::vector<Work*> st;
    for (int i = 1; i <= 4; ++i) st.push_back(&b.add<Work>("stage" + std::to_string(i), microseconds(i == slow ? 40 : 4)));
    auto& dst = b.add<Collector<>>("sink", &got, microseconds(4));
    b.connect(src.out, st[0]->in, 4);
    for (int i = 0; i < 3; ++i) b.connect(st[static_cast<std::size_t>(i)]->out, st[static_cast<std::size_t>(i) + 1]->in, 4);
    b.connect(st[3]->out, dst.in, 4);
    Graph g = std::move(b).build();
    return run(g, two_virtual_cores());
  };
  const std::vector<std::string> chain = {"source", "stage1", "stage2", "stage3", "stage4", "sink"};
  holds(make, [&](const RunResult& run) -> std::string {
    const ProfileReport r = analyse(run.profile);
    bool ok = r.bottleneck.unit == "stage" + std::to_string(slow);
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const std::string name = chain[i] + ".out -> " + chain[i + 1] + ".in";
      const auto& ch = channel_of(r, name);
      if (static_cast<int>(i) < slow)  // before the slow stage
        ok = ok && ch.full_share > 0.5 && ch.state == "full" && lists(r.bottleneck.upstream, name);
      else
        ok = ok && ch.empty_share > 0.5 && ch.state == "empty" && lists(r.bottleneck.downstream, name);
    }
    return ok ? "" : shares(r);
  });
}
INSTANTIATE_TEST_SUITE_P(Analysis, SlowStage, testing::Values(2, 3), [](const testing::TestParamInfo<int>& i) {
  return "stage" + std::to_string(i.param);
});

// A slow stage replicated three times is one unit of the report, and the bottleneck.
TEST(Analysis, ReplicatedSlowStageIsReportedAsOneStage) {
  auto make = [] {
    GraphBuilder b("replicated");
    std::vector<std::int64_t> got;
    auto& src = b.add<Counter<>>("source", 300, microseconds(4));
    auto slow = replicate<Work>(b, "slow", 3, 2, std::chrono::nanoseconds(microseconds(90)));
    auto& dst = b.add<Collector<>>("sink", &got, microseconds(4));
    b.connect(src.out, slow.in, 4);
    b.connect(slow.out, dst.in, 4);
    Graph g = std::move(b).build();
    return run(g, two_virtual_cores());
  };
  holds(make, [](const RunResult& run) -> std::string {
    const ProfileReport r = analyse(run.profile);
    const UnitReport* u = unit_of(r, "slow");
    if (!u) return "no unit 'slow'\n" + r.to_text();
    EXPECT_EQ(u->replicas, 3u);
    EXPECT_EQ(u->members.size(), 5u);  // 3 replicas, distribute, collect
    EXPECT_EQ(u->kind, "work");
    EXPECT_EQ(u->parallelism, 2u);
    EXPECT_EQ(unit_of(r, "slow/0"), nullptr);
    EXPECT_EQ(unit_of(r, "slow/distribute"), nullptr);
    for (const auto& p : r.processes)
      if (p.name.rfind("slow/", 0) == 0) {
        EXPECT_EQ(p.unit, "slow") << p.name;
      }
    const bool ok = r.bottleneck.unit == "slow" && r.bottleneck.replicas == 3 && r.bottleneck.load > 0.6;
    return ok ? "" : shares(r);
  });
}

// ---- the criterion on hand-made profiles --------------------------------------------------

ProcessProfile proc(const std::string& name, const std::string& kind, double work, double in, double out) {
  ProcessProfile p;
  p.name = name;
  p.kind = kind;
  p.work_share = work;
  p.wait_in_share = in;
  p.wait_out_share = out;
  p.work_ns = work * 1e6;
  p.wait_in_ns = in * 1e6;
  p.wait_out_ns = out * 1e6;
  return p;
}
ChannelProfile chan(const std::string& from, const std::string& to, double full, double empty) {
  ChannelProfile c;
  c.name = from + ".out -> " + to + ".in";
  c.producer = from;
  c.consumer = to;
  c.depth = 2;
  c.tokens = 10;
  c.full_share = full;
  c.empty_share = empty;
  return c;
}

TEST(AnalysisCriterion, ReplicasGroupOnlyWhenTheyFormAStage) {
  Profile p;
  p.graph = "g";
  p.threads = 4;
  p.wall_ns = 1e6;
  p.processes = {proc("a/distribute", "distribute", 0.05, 0, 0.1),  proc("a/0", "raster_core", 0.6, 0.1, 0),
                 proc("a/1", "raster_core", 0.4, 0.3, 0),           proc("a/collect", "collect", 0.05, 0.5, 0),
                 proc("s/pairwise_core/0", "pairwise_core", 0.2, 0, 0), proc("s/pairwise_core/1", "pairwise_core", 0.2, 0, 0),
                 proc("x/0", "k1", 0.1, 0, 0),                      proc("y/0", "k1", 0.1, 0, 0),
                 proc("y/1", "k2", 0.1, 0, 0)};
  AnalysisOptions o;
  o.claim = BottleneckClaim{"raster_core", "a test: the raster cores are the critical path"};
  const ProfileReport r = analyse(p, nullptr, o);
  const UnitReport* a = unit_of(r, "a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->replicas, 2u);
  EXPECT_NEAR(a->work_share, 0.5, 1e-12);  // the replicas' mean
  EXPECT_NEAR(a->load, 0.5, 1e-12);        // (0.6 + 0.4) / min(2, 4 threads)
  const UnitReport* pc = unit_of(r, "s/pairwise_core");  // parallel cores without distribute/collect
  ASSERT_NE(pc, nullptr);
  EXPECT_EQ(pc->replicas, 2u);
  EXPECT_NE(unit_of(r, "x/0"), nullptr);  // one numbered process is no stage
  EXPECT_NE(unit_of(r, "y/0"), nullptr);  // nor are two of different kinds
  EXPECT_NE(unit_of(r, "y/1"), nullptr);
  EXPECT_EQ(r.bottleneck.unit, "a");
  EXPECT_TRUE(r.claim.stated);
  EXPECT_TRUE(r.claim.applicable);
  EXPECT_TRUE(r.claim.holds);
  EXPECT_NEAR(r.claim.work_fraction, 1.0 / 1.8, 1e-12);  // of 1.8 in all
  EXPECT_NE(r.claim.statement.find("HOLDS"), std::string::npos);
  EXPECT_NE(r.claim.statement.find("a test: the raster cores"), std::string::npos);
  // The same claim about another kind does not hold, and says which unit is the bottleneck.
  o.claim = BottleneckClaim{"pairwise_core", "a test"};
  const ProfileReport q = analyse(p, nullptr, o);
  EXPECT_TRUE(q.claim.applicable);
  EXPECT_FALSE(q.claim.holds);
  EXPECT_NE(q.claim.statement.find("does NOT hold here: the bottleneck is the stage 'a'"), std::string::npos);
  // Without a claim the report states none: the runtime knows no kinds of its own.
  EXPECT_FALSE(analyse(p).claim.stated);
  EXPECT_NE(analyse(p).claim.statement.find("none stated"), std::string::npos);
}

TEST(AnalysisCriterion, OnOneThreadAStageCountsItsWholeWork) {
  Profile p;
  p.threads = 1;
  p.wall_ns = 1e6;
  // Two replicas of 0.3 each do more than the single process of 0.4 on one thread.
  p.processes = {proc("st/0", "core", 0.3, 0, 0), proc("st/1", "core", 0.3, 0, 0), proc("single", "other", 0.4, 0, 0)};
  EXPECT_EQ(analyse(p).bottleneck.unit, "st");
  p.threads = 2;  // with a thread each, the replicas need 0.3 of the run, the single one 0.4
  EXPECT_EQ(analyse(p).bottleneck.unit, "single");
}

TEST(AnalysisCriterion, AProcessBlockedOnOutputIsNoCandidateAndTheChainIsWalked) {
  Profile p;
  p.threads = 4;
  p.wall_ns = 1e6;
  // a -> b -> c -> d: b works most (0.6) but is blocked on output 0.55 of the run, so c (0.5,
  // never blocked) is the limit; a -> b and b -> c are full, c -> d is empty.
  p.processes = {proc("a", "src", 0.2, 0, 0.75), proc("b", "mid", 0.6, 0, 0.55), proc("c", "slow", 0.5, 0, 0), proc("d", "sink", 0.1, 0.8, 0)};
  p.channels = {chan("a", "b", 0.75, 0), chan("b", "c", 0.55, 0), chan("c", "d", 0, 0.8)};
  const ProfileReport r = analyse(p);
  EXPECT_EQ(r.bottleneck.unit, "c");
  ASSERT_EQ(r.bottleneck.upstream.size(), 2u);
  EXPECT_EQ(r.bottleneck.upstream[0].channel, "b.out -> c.in");
  EXPECT_EQ(r.bottleneck.upstream[0].hop, 1);
  EXPECT_EQ(r.bottleneck.upstream[1].channel, "a.out -> b.in");
  EXPECT_EQ(r.bottleneck.upstream[1].hop, 2);
  ASSERT_EQ(r.bottleneck.downstream.size(), 1u);
  EXPECT_EQ(r.bottleneck.downstream[0].channel, "c.out -> d.in");
  EXPECT_FALSE(r.claim.applicable);
  EXPECT_NE(r.to_text().find("BOTTLENECK: process 'c'"), std::string::npos);
}

// ---- the forms ----------------------------------------------------------------------------

// A small well-formedness check: every tag closed in order, attributes quoted, no NaN.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = s.find('<', i)) != std::string::npos) {
    const std::size_t e = s.find('>', i);
    if (e == std::string::npos) return "unterminated tag";
    const std::string tag = s.substr(i + 1, e - i - 1);
    i = e + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "odd quotes in <" + tag + ">";
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return "unbalanced </" + tag.substr(1) + ">";
      stack.pop_back();
      continue;
    }
    if (tag.back() == '/') continue;
    stack.push_back(tag.substr(0, tag.find_first_of(" \n")));
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  // "nan" or "inf" as a word of its own (std::regex trips GCC 12's -Wmaybe-uninitialized under ASan).
  for (const std::string word : {"nan", "inf"}) {
    for (std::size_t at = s.find(word); at != std::string::npos; at = s.find(word, at + 1)) {
      const bool before = at == 0 || !std::isalpha(static_cast<unsigned char>(s[at - 1]));
      const bool after = at + 3 >= s.size() || !std::isalpha(static_cast<unsigned char>(s[at + 3]));
      if (before && after) return "a NaN or infinity";
    }
  }
  return {};
}

TEST(AnalysisForms, OccupancySvgAndReportJsonAreWellFormed) {
  GraphBuilder b("forms");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("source", 200, microseconds(2));
  auto mid = replicate<Work>(b, "mid", 2, 2, std::chrono::nanoseconds(microseconds(10)));
  auto& dst = b.add<Collector<>>("sink", &got, microseconds(1));
  b.connect(src.out, mid.in, 4);
  b.connect(mid.out, dst.in, 3);
  Graph g = std::move(b).build();
  RunResult run_result = run(g, tbb2(true));
  ASSERT_TRUE(run_result.ok());
  ASSERT_TRUE(run_result.trace);

  const std::string svg = occupancy_svg(run_result.profile, *run_result.trace);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(xml_problem(svg), "");
  std::size_t charts = 0;
  for (std::size_t at = 0; (at = svg.find("<g>", at)) != std::string::npos; ++at) ++charts;
  EXPECT_EQ(charts, 6u);  // 6 channels carried tokens: source->distribute, 2 in, 2 out, collect->sink
  EXPECT_NE(svg.find("source.out -&gt; mid/distribute.in"), std::string::npos);
  const std::string two = occupancy_svg(run_result.profile, *run_result.trace, 2);
  std::size_t two_charts = 0;
  for (std::size_t at = 0; (at = two.find("<g>", at)) != std::string::npos; ++at) ++two_charts;
  EXPECT_EQ(two_charts, 2u);

  const ProfileReport r = analyse(run_result.profile, &*run_result.trace);
  EXPECT_TRUE(r.trace_used);
  const auto j = nlohmann::json::parse(r.to_json());
  EXPECT_EQ(j.at("schema"), "mcpl.profile_report/2");
  for (const char* k : {"graph", "executor", "threads", "wall_ns", "work_ns", "cpu_utilisation", "channels", "processes", "units", "kinds",
                        "bottleneck", "claim", "options"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["channels"].size(), run_result.profile.channels.size());
  for (const char* k : {"name", "depth", "tokens", "high_water", "mean_occupancy", "full_share", "empty_share", "producer_stall_ns",
                        "consumer_stall_ns", "time_at_depth_share", "time_empty_share", "state", "producer_unit", "consumer_unit"})
    EXPECT_TRUE(j["channels"][0].contains(k)) << k;
  for (const auto& c : j["channels"]) {
    ASSERT_TRUE(c["time_at_depth_share"].is_number());
    EXPECT_GE(c["time_at_depth_share"].get<double>(), 0.0);
    EXPECT_LE(c["time_at_depth_share"].get<double>() + c["time_empty_share"].get<double>(), 1.0 + 1e-9);
  }
  EXPECT_EQ(j["units"].size(), 3u);  // source, mid (4 processes), sink
  for (const char* k : {"found", "unit", "kind", "replicas", "load", "upstream", "downstream", "runner_up", "cpu_bound"})
    EXPECT_TRUE(j["bottleneck"].contains(k)) << k;
  EXPECT_FALSE(j["claim"]["stated"].get<bool>());
  const std::string text = r.to_text();
  EXPECT_NE(text.find("BOTTLENECK:"), std::string::npos);
  EXPECT_NE(text.find("claim: none stated"), std::string::npos);
}

TEST(AnalysisForms, EmptyProfileGivesAReportWithoutABottleneck) {
  Profile p;
  const ProfileReport r = analyse(p);
  EXPECT_FALSE(r.bottleneck.found);
  EXPECT_NE(r.to_text().find("none"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::accept(r.to_json()));
  Trace t;
  EXPECT_EQ(xml_problem(occupancy_svg(p, t)), "");
}

}  // namespace
}  // namespace mcpl::test
