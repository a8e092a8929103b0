// Profiling counters on known rate mismatches, and the three export formats.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <map>
#include <sstream>
#include <tuple>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

using std::chrono::microseconds;

RunOptions tbb2() {
  RunOptions o;
  o.executor = ExecutorKind::tbb;
  o.threads = 2;
  return o;
}

RunOptions virtual_time() {
  RunOptions o;
  o.clock = ClockKind::virtual_time;
  return o;
}

std::string describe(const Profile& prof) {
  const auto& p = prof.process("producer");
  const auto& c = prof.process("consumer");
  const auto& ch = prof.channels.at(0);
  std::ostringstream o;
  o << "producer work " << p.work_share << " wait-out " << p.wait_out_share << "; consumer work " << c.work_share << " wait-in "
    << c.wait_in_share << "; channel full " << ch.full_share << " empty " << ch.empty_share << " mean occupancy "
    << ch.mean_occupancy << " max " << ch.high_water;
  return o.str();
}

// Consumer three times slower, in virtual time: the producer (the fast side) waits on FULL
// exactly what the arithmetic says, the consumer (the slow side) works all the time but for the
// first token and never waits on its output. 400 tokens, depth 4: the producer writes token k
// when token k - 4 has been read, so its last write is when token 395 is read, 20 + 60 x 395 us.
TEST(Profile, FastProducerWaitsOnAFullChannelSlowConsumerDoesNot) {
  const auto r = pair_run(microseconds(20), microseconds(60), 400, 4, virtual_time());
  const Profile& prof = r.profile;
  const auto& p = prof.process("producer");
  const auto& c = prof.process("consumer");
  const auto& ch = prof.channels.at(0);
  SCOPED_TRACE(describe(prof));
  EXPECT_EQ(ch.tokens, 400u);
  EXPECT_EQ(ch.high_water, 4u);
  const double wall = (20 + 60 * 400) * 1e3;
  EXPECT_DOUBLE_EQ(prof.wall_ns, wall);
  EXPECT_DOUBLE_EQ(p.wait_out_ns, (20 + 60 * 395 - 20 * 400) * 1e3);
  EXPECT_DOUBLE_EQ(p.wait_in_ns, 0);
  EXPECT_DOUBLE_EQ(c.work_ns, 60 * 400 * 1e3);
  EXPECT_DOUBLE_EQ(c.wait_in_ns, 20e3);
  // The channel's own counters, against the same arithmetic (the channel keeps them apart from
  // the processes' waits): FULL for as long as the producer waited, EMPTY for the first token.
  EXPECT_DOUBLE_EQ(ch.full_wait_ns, (20 + 60 * 395 - 20 * 400) * 1e3);
  EXPECT_DOUBLE_EQ(ch.full_share, (20 + 60 * 395 - 20 * 400) / (20.0 + 60 * 400));
  EXPECT_DOUBLE_EQ(ch.empty_wait_ns, 20e3);
  EXPECT_GT(ch.mean_occupancy, 3.9);  // full but for the instants a slot is freed and refilled
}

// Producer three times slower: now the consumer waits on EMPTY 40 us of every 60 and the producer
// never blocks.
TEST(Profile, FastConsumerWaitsOnAnEmptyChannelSlowProducerDoesNot) {
  const auto r = pair_run(microseconds(60), microseconds(20), 400, 4, virtual_time());
  const Profile& prof = r.profile;
  const auto& p = prof.process("producer");
  const auto& c = prof.process("consumer");
  const auto& ch = prof.channels.at(0);
  SCOPED_TRACE(describe(prof));
  EXPECT_DOUBLE_EQ(prof.wall_ns, (60 * 400 + 20) * 1e3);
  EXPECT_DOUBLE_EQ(c.wait_in_ns, (60 + 40 * 399) * 1e3);
  EXPECT_DOUBLE_EQ(ch.empty_wait_ns, (60 + 40 * 399) * 1e3);
  EXPECT_DOUBLE_EQ(ch.empty_share, (60 + 40 * 399) / (60.0 * 400 + 20));
  EXPECT_DOUBLE_EQ(p.wait_out_ns, 0);
  EXPECT_DOUBLE_EQ(p.work_ns, 60 * 400 * 1e3);
  EXPECT_DOUBLE_EQ(ch.full_share, 0);
  EXPECT_EQ(ch.high_water, 1u);
  EXPECT_DOUBLE_EQ(ch.mean_occupancy, 0);  // every token is read the instant it is written
}

// The same mismatch on two threads and the wall clock, against what the producer itself saw: it
// times each of its writes with its own clock, and the channel's FULL time cannot exceed the time
// the producer spent in them, nor fall far below it once the time it then sat woken but waiting
// for a thread is added; the shares are shares.
TEST(Profile, OnTheWallClockTheFullTimeIsWhatTheProducerSpentWriting) {
  using clock = std::chrono::steady_clock;
  constexpr int kTokens = 200;
  GraphBuilder b("pair");
  std::vector<std::int64_t> got;
  auto& src = b.add<FnProcess>("producer");
  auto& out = src.output<std::int64_t>("out");
  double writing_ns = 0;  // the producer's own count
  src.body([&src, &out, &writing_ns]() -> Task {
    for (std::int64_t i = 0; i < kTokens; ++i) {
      co_await src.work_for(microseconds(20));
      const auto t0 = clock::now();
      co_await out.write(i);
      writing_ns += std::chrono::duration<double, std::nano>(clock::now() - t0).count();
    }
  });
  auto& dst = b.add<Collector<>>("consumer", &got, microseconds(60));
  b.connect(out, dst.in, 4);
  Graph g = std::move(b).build();
  const RunResult r = run(g, tbb2());
  ASSERT_TRUE(r.ok());
  const Profile& prof = r.profile;
  const auto& ch = prof.channels.at(0);
  EXPECT_EQ(got.size(), static_cast<std::size_t>(kTokens));
  EXPECT_EQ(ch.tokens, static_cast<std::uint64_t>(kTokens));
  EXPECT_LE(ch.high_water, 4u);
  EXPECT_LE(ch.full_wait_ns, writing_ns + 1e3);
  // The consumer takes 60 us a token against the producer's 20: the producer writes into a full
  // channel nearly every time, and most of its writing is waiting.
  EXPECT_GE(ch.full_wait_ns + prof.process("producer").ready_ns, 0.5 * writing_ns);
  EXPECT_GT(writing_ns, 100 * 40e3 * 0.5);  // about 40 us a token, 196 times
  for (const auto& p : prof.processes) {
    EXPECT_GE(p.work_share, 0);
    EXPECT_LE(p.work_share + p.wait_in_share + p.wait_out_share, 1.0 + 1e-9) << p.name;
  }
  EXPECT_GE(prof.wall_ns, 200 * 60e3);  // the consumer's declared CPU work alone
}

// On one thread the run is at least the sum of both sides' work, and the work is within it.
TEST(Profile, SequentialWorkIsWithinTheWallTime) {
  RunOptions o;
  auto r = pair_run(microseconds(20), microseconds(40), 200, 4, o);
  double work = 0;
  for (const auto& p : r.profile.processes) work += p.work_ns;
  EXPECT_LE(work, r.profile.wall_ns);
  EXPECT_GE(work, 200 * 60e3);  // work_for spins on CPU time: a preempted spin only lasts longer
}

TEST(Profile, JsonCarriesTheDocumentedKeys) {
  auto r = pair_run(microseconds(0), microseconds(0), 1000, 8, RunOptions{});
  const auto j = nlohmann::json::parse(r.profile.to_json());
  EXPECT_EQ(j.at("schema"), "mcpl.profile/1");
  EXPECT_EQ(j.at("executor"), "sequential");
  ASSERT_EQ(j.at("channels").size(), 1u);
  for (const char* k : {"name", "producer", "consumer", "type", "depth", "initial_depth", "tokens", "high_water", "mean_occupancy",
                        "full_wait_ns", "empty_wait_ns", "full_share", "empty_share"})
    EXPECT_TRUE(j["channels"][0].contains(k)) << k;
  EXPECT_EQ(j["channels"][0]["tokens"], 1000);
  ASSERT_EQ(j.at("processes").size(), 2u);
  for (const char* k : {"name", "kind", "work_ns", "wait_in_ns", "wait_out_ns", "ready_ns", "slices", "work_share"})
    EXPECT_TRUE(j["processes"][0].contains(k)) << k;
}

TEST(Profile, ChromeTraceHasATrackPerProcessACounterPerChannelAndNoOverlaps) {
  RunOptions o = tbb2();
  o.trace = true;
  auto r = pair_run(microseconds(5), microseconds(15), 200, 4, o);
  ASSERT_TRUE(r.trace);
  std::ostringstream os;
  r.trace->write_chrome(os);
  const auto j = nlohmann::json::parse(os.str());
  std::map<int, std::string> tracks;
  std::map<int, std::vector<std::pair<double, double>>> slices;
  int counters = 0;
  for (const auto& e : j.at("traceEvents")) {
    if (e["ph"] == "M" && e["name"] == "thread_name") tracks[e["tid"]] = e["args"]["name"];
    if (e["ph"] == "X") slices[e["tid"]].push_back({e["ts"].get<double>(), e["ts"].get<double>() + e["dur"].get<double>()});
    if (e["ph"] == "C") {
      EXPECT_EQ(e["name"], "producer.out -> consumer.in");
      ++counters;
    }
  }
  EXPECT_EQ(tracks.size(), 2u);
  EXPECT_GT(counters, 10);
  for (auto& [tid, v] : slices) {
    EXPECT_TRUE(tracks.count(tid));
    std::sort(v.begin(), v.end());
    for (std::size_t i = 1; i < v.size(); ++i) EXPECT_LE(v[i - 1].second, v[i].first + 1e-6) << "overlapping slices on track " << tid;
  }
  EXPECT_FALSE(j["otherData"]["truncated"].get<bool>());
}

TEST(Profile, TraceStopsAtItsCapAndSaysSo) {
  RunOptions o;
  o.trace = true;
  o.trace_event_cap = 50;
  auto r = pair_run(microseconds(0), microseconds(0), 5000, 2, o);
  ASSERT_TRUE(r.trace);
  EXPECT_TRUE(r.trace->truncated);
  EXPECT_LE(r.trace->slices.size() + r.trace->counters.size(), 50u);
  std::ostringstream os;
  r.trace->write_chrome(os);
  EXPECT_NE(os.str().find("trace truncated: event cap of 50 reached"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::accept(os.str()));
}

// The exporter's colouring, on a profile with known shares (timing-free).
std::pair<int, int> red_and_blue_of_edge(const Profile& p) {
  const std::string dot = p.to_dot();
  EXPECT_NE(dot.find("\"a\" -> \"b\""), std::string::npos) << dot;
  const auto at = dot.find(", color=\"#");
  EXPECT_NE(at, std::string::npos) << dot;
  const std::string hex = dot.substr(at + 10, 6);
  return {std::stoi(hex.substr(0, 2), nullptr, 16), std::stoi(hex.substr(4, 2), nullptr, 16)};
}

TEST(Profile, DotColoursABackpressuredChannelRedAndAStarvedOneBlue) {
  Profile p;
  p.graph = "g";
  p.wall_ns = 1e6;
  p.processes = {ProcessProfile{}, ProcessProfile{}};
  p.processes[0].name = "a";
  p.processes[1].name = "b";
  ChannelProfile c;
  c.name = "a.out -> b.in";
  c.producer = "a";
  c.consumer = "b";
  c.full_share = 0.8;
  c.empty_share = 0.05;
  p.channels = {c};
  auto [red, blue] = red_and_blue_of_edge(p);
  EXPECT_GT(red, blue + 100);
  p.channels[0].full_share = 0.05;
  p.channels[0].empty_share = 0.8;
  std::tie(red, blue) = red_and_blue_of_edge(p);
  EXPECT_GT(blue, red + 100);
  p.channels[0].full_share = p.channels[0].empty_share = 0.0;
  std::tie(red, blue) = red_and_blue_of_edge(p);
  EXPECT_NEAR(red, blue, 2);  // no stall: grey
}

}  // namespace
}  // namespace mcpl::test

namespace mcpl {
namespace {

// The readable picture: a replicated stage is one node with its replica count, a cluster is a
// box, the channels between two nodes are one edge; full keeps every process and channel.
TEST(Profile, DotDrawsAReplicatedStageAsOneNodeInItsClusterUnlessFull) {
  Profile p;
  p.graph = "g";
  p.wall_ns = 1e6;
  const std::vector<std::string> names = {"src", "s/stage/distribute", "s/stage/0", "s/stage/1", "s/stage/2", "s/stage/collect", "sink"};
  for (const std::string& n : names) {
    ProcessProfile pp;
    pp.name = n;
    pp.kind = n.find("stage/") != std::string::npos && n.back() >= '0' && n.back() <= '9' ? "core" : n;
    pp.cluster = n.rfind("s/", 0) == 0 ? "s" : "";
    pp.work_share = n.rfind("s/stage/", 0) == 0 ? 0.3 : 0.1;
    p.processes.push_back(pp);
  }
  p.groups = {ProcessGroup{"s/stage", {"s/stage/0", "s/stage/1", "s/stage/2"}, "s/stage/distribute", "s/stage/collect"}};
  auto channel = [&p](const std::string& a, const std::string& b, std::size_t depth) {
    ChannelProfile c;
    c.name = a + ".out -> " + b + ".in";
    c.producer = a;
    c.consumer = b;
    c.depth = depth;
    c.tokens = 10;
    p.channels.push_back(c);
  };
  channel("src", "s/stage/distribute", 4);
  for (int k = 0; k < 3; ++k) {
    channel("s/stage/distribute", "s/stage/" + std::to_string(k), 2);
    channel("s/stage/" + std::to_string(k), "s/stage/collect", 2);
  }
  channel("s/stage/collect", "sink", 4);
  channel("src", "sink", 8);
  const std::string dot = p.to_dot();
  EXPECT_NE(dot.find("subgraph \"cluster_0\" {\n    label=\"s\";"), std::string::npos) << dot;
  EXPECT_NE(dot.find("stage\\nx 3 (core)\\nwork 30% each"), std::string::npos) << dot;
  EXPECT_EQ(dot.find("s/stage/1"), std::string::npos) << dot;  // the replicas are the stage's node
  EXPECT_NE(dot.find("\"src\" -> \"s/stage\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"s/stage\" -> \"sink\""), std::string::npos) << dot;
  std::size_t edges = 0;
  for (std::size_t at = dot.find(" -> "); at != std::string::npos; at = dot.find(" -> ", at + 1)) ++edges;
  EXPECT_EQ(edges, 3u) << dot;
  const std::string full = p.to_dot(true);
  std::size_t full_edges = 0;
  for (std::size_t at = full.find("\" -> \""); at != std::string::npos; at = full.find("\" -> \"", at + 1)) ++full_edges;
  EXPECT_EQ(full_edges, p.channels.size()) << full;
  EXPECT_NE(full.find("\"s/stage/1\""), std::string::npos);
}

}  // namespace
}  // namespace mcpl
