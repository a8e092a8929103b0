// Faults injected into a running graph, on every executor: a process that throws at a chosen
// token, one that stops reading, one that returns without finishing its stream, one that writes
// after closing its channel. Each run ends (never hangs) with an error or a deadlock report that
// names the process, every body is unwound, and the profile and trace of the run up to the fault
// are whole, valid JSON (ProcessFailure::partial()). Nothing leaks: the ASan tree runs these.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <sstream>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

std::atomic<int> alive{0};  // bodies whose frame is still alive
struct Guard {
  Guard() { ++alive; }
  ~Guard() { --alive; }
  Guard(const Guard&) = delete;
  Guard& operator=(const Guard&) = delete;
};

// What a stage does to the stream it forwards.
enum class Fault { none, throw_at, stop_reading, return_early, write_after_close };

struct Faulty : Process {
  In<int> in{this, "in"};
  In<int> never{this, "never"};  // a channel nothing is written to
  Out<int> out{this, "out"};
  Fault fault;
  int at;
  Faulty(Fault f, int k) : fault(f), at(k) {}
  Task run() override {
    Guard g;
    int seen = 0;
    while (auto v = co_await in.read()) {
      ++seen;
      if (seen == at) {
        if (fault == Fault::throw_at) throw std::runtime_error("injected at token " + std::to_string(seen));
        if (fault == Fault::stop_reading) {
          (void)co_await never.read();  // waits for ever on a channel that gets nothing
        }
        if (fault == Fault::return_early) co_return;  // the engine closes `out`; `in` is left full
        if (fault == Fault::write_after_close) {
          out.close();
          co_await out.write(*v);
        }
      }
      co_await out.write(*v);
    }
  }
};

struct Endless : Process {  // a source only the fault can stop
  Out<int> out{this, "out"};
  Out<int> quiet{this, "quiet"};  // feeds Faulty::never: open, never written
  Task run() override {
    Guard g;
    for (int i = 0;; ++i) co_await out.write(i);
  }
};

struct Counting : Process {
  In<int> in{this, "in"};
  std::vector<int>* got;
  explicit Counting(std::vector<int>* g) : got(g) {}
  Task run() override {
    Guard g;
    while (auto v = co_await in.read()) got->push_back(*v);
  }
};

struct Built {
  std::vector<int> got;
  Graph graph;
  Built(Fault f, int at) : graph(build(f, at)) {}
  Graph build(Fault f, int at) {
    GraphBuilder b("faulty");
    auto& src = b.add<Endless>("source");
    auto& mid = b.add<Faulty>("faulty", f, at);
    auto& snk = b.add<Counting>("sink", &got);
    b.connect(src.out, mid.in, 4);
    b.connect(src.quiet, mid.never, 1);
    b.connect(mid.out, snk.in, 4);
    return std::move(b).build();
  }
};

RunOptions traced(const ExecCase& c) {
  RunOptions o = c.options();
  o.trace = true;
  return o;
}

// The partial result of a failed run: its profile and trace parse, and name every process.
void expect_whole_artefacts(const RunResult& r) {
  EXPECT_EQ(r.status, RunStatus::failed);
  const nlohmann::json prof = nlohmann::json::parse(r.profile.to_json());
  EXPECT_EQ(prof["processes"].size(), 3u);
  ASSERT_TRUE(r.trace.has_value());
  std::ostringstream t;
  r.trace->write_chrome(t);
  const nlohmann::json trace = nlohmann::json::parse(t.str());
  std::size_t named = 0;
  for (const auto& e : trace["traceEvents"])
    if (e.value("name", "") == "thread_name") ++named;
  EXPECT_GE(named, 3u);
}

class Faults : public testing::TestWithParam<ExecCase> {};

TEST_P(Faults, AThrowAtAChosenTokenEndsTheRunNamingTheProcessWithItsProfileWhole) {
  for (int at : {1, 37}) {
    Built b(Fault::throw_at, at);
    try {
      (void)run(b.graph, traced(GetParam()));
      ADD_FAILURE() << "the run did not fail";
    } catch (const ProcessFailure& f) {
      EXPECT_EQ(f.process(), "faulty");
      EXPECT_NE(std::string(f.what()).find("injected at token " + std::to_string(at)), std::string::npos) << f.what();
      ASSERT_NE(f.partial(), nullptr);
      expect_whole_artefacts(*f.partial());
      // The sink got at most the tokens before the fault, in order.
      EXPECT_LT(b.got.size(), static_cast<std::size_t>(at));
      for (std::size_t i = 0; i < b.got.size(); ++i) EXPECT_EQ(b.got[i], static_cast<int>(i));
    }
    EXPECT_EQ(alive.load(), 0) << "a body was left suspended";
  }
}

TEST_P(Faults, AProcessThatStopsReadingIsADeadlockThatNamesIt) {
  Built b(Fault::stop_reading, 10);
  const RunResult r = run(b.graph, GetParam().options());
  ASSERT_EQ(r.status, RunStatus::deadlocked);
  ASSERT_TRUE(r.deadlock.has_value());
  bool faulty_waits = false, source_blocked = false;
  for (const WaitingProcess& w : r.deadlock->waiting) {
    if (w.process == "faulty" && w.reading && w.channel.find("never") != std::string::npos) faulty_waits = true;
    if (w.process == "source" && !w.reading && w.other_end == "faulty") source_blocked = true;
  }
  EXPECT_TRUE(faulty_waits) << r.deadlock->message;
  EXPECT_TRUE(source_blocked) << r.deadlock->message;
  EXPECT_NE(r.deadlock->message.find("faulty"), std::string::npos) << r.deadlock->message;
  EXPECT_EQ(b.got.size(), 9u);  // every token it forwarded arrived
  EXPECT_EQ(alive.load(), 0);
}

TEST_P(Faults, AProcessThatReturnsEarlyEndsItsStreamAndLeavesItsProducerBlocked) {
  Built b(Fault::return_early, 10);
  const RunResult r = run(b.graph, GetParam().options());
  // The sink saw the end of the stream after the 9 tokens forwarded; the source, whose reader is
  // gone, is reported blocked on a channel whose other end has finished.
  EXPECT_EQ(b.got.size(), 9u);
  ASSERT_EQ(r.status, RunStatus::deadlocked);
  bool reported = false;
  for (const WaitingProcess& w : r.deadlock->waiting)
    if (w.process == "source" && !w.reading && w.other_end == "faulty" && w.other_end_done) reported = true;
  EXPECT_TRUE(reported) << r.deadlock->message;
  EXPECT_EQ(alive.load(), 0);
}

TEST_P(Faults, AWriteAfterCloseFailsNamingTheChannel) {
  Built b(Fault::write_after_close, 5);
  try {
    (void)run(b.graph, traced(GetParam()));
    ADD_FAILURE() << "a write after close was accepted";
  } catch (const ProcessFailure& f) {
    EXPECT_EQ(f.process(), "faulty");
    EXPECT_NE(std::string(f.what()).find("write to 'faulty.out' after it was closed"), std::string::npos) << f.what();
    ASSERT_NE(f.partial(), nullptr);
    expect_whole_artefacts(*f.partial());
  }
  // At most the 4 tokens before it, in order: on several threads the failure may cancel the sink
  // before it has read them all (a TSan run saw 0).
  EXPECT_LE(b.got.size(), 4u);
  for (std::size_t i = 0; i < b.got.size(); ++i) EXPECT_EQ(b.got[i], static_cast<int>(i));
  EXPECT_EQ(alive.load(), 0);
}

INSTANTIATE_TEST_SUITE_P(Executors, Faults, testing::ValuesIn(all_executors()), exec_name);

}  // namespace
}  // namespace mcpl::test
