// hls_stream.h's two simulation modes on a reconvergent dataflow region: C simulation
// (sequential, unbounded) passes whatever the depths; the concurrent simulation (a thread per
// process, streams bounded at their depth) reports the deadlock a too-shallow stream causes,
// as co-simulation would hang on it, and passes with the depth the schedule needs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "ap_fixed.h"
#include "hls_stream.h"

namespace mcpl::hw_test {
namespace {

typedef ap_fixed<16, 4> token;
const int N = 12;  // tokens per run
const int K = 4;   // the batch stage's burst

void fork(hls::stream<token>& in, hls::stream<token>& to_short, hls::stream<token>& to_long) {
  for (int i = 0; i < N; ++i) {
    const token t = in.read();
    to_short.write(t);
    to_long.write(token(t * 2));
  }
}

// Reads K tokens before it writes any: the long branch delivers in bursts.
void batch(hls::stream<token>& in, hls::stream<token>& out) {
  for (int b = 0; b < N / K; ++b) {
    token buf[K];
    for (int k = 0; k < K; ++k) buf[k] = in.read();
    for (int k = 0; k < K; ++k) out.write(buf[k]);
  }
}

void join(hls::stream<token>& a, hls::stream<token>& b, hls::stream<token>& out) {
  for (int i = 0; i < N; ++i) {
    const token x = a.read();
    const token y = b.read();
    out.write(token(x + y));
  }
}

// The region: the short branch's depth is the template argument.
template <int SHORT_DEPTH>
void top(hls::stream<token>& in, hls::stream<token>& out) {
#pragma HLS DATAFLOW
  MCPL_DATAFLOW_BEGIN(top);
  hls::stream<token, SHORT_DEPTH> to_short("fork_to_join");
  hls::stream<token, 2> to_long("fork_to_batch");
  hls::stream<token, 2> batched("batch_to_join");
  MCPL_DATAFLOW_CALL(fork, in, to_short, to_long);
  MCPL_DATAFLOW_CALL(batch, to_long, batched);
  MCPL_DATAFLOW_CALL(join, to_short, batched, out);
  MCPL_DATAFLOW_END;
}

template <int SHORT_DEPTH>
std::vector<double> simulate(mcpl_hls_sim::mode m) {
  mcpl_hls_sim::set_mode(m);
  hls::stream<token> in("in"), out("out");
  for (int i = 0; i < N; ++i) in.write(token(0.125 * i));
  top<SHORT_DEPTH>(in, out);
  std::vector<double> got;
  while (!out.empty()) got.push_back(out.read().to_double());
  return got;
}

std::vector<double> expected() {
  std::vector<double> v;
  for (int i = 0; i < N; ++i) v.push_back(0.375 * i);
  return v;
}

TEST(HlsStream, CSimulationPassesWhateverTheDepths) {
  EXPECT_EQ(simulate<1>(mcpl_hls_sim::sequential), expected());
  EXPECT_EQ(simulate<K>(mcpl_hls_sim::sequential), expected());
}

TEST(HlsStream, ConcurrentSimulationPassesWithTheDepthTheScheduleNeeds) {
  for (int i = 0; i < 20; ++i) EXPECT_EQ(simulate<K>(mcpl_hls_sim::concurrent), expected());
}

TEST(HlsStream, ConcurrentSimulationReportsTheDeadlockOfAShallowStream) {
  // fork fills fork_to_join while batch waits for its burst and join waits for batch.
  EXPECT_EXIT(simulate<1>(mcpl_hls_sim::concurrent), testing::ExitedWithCode(1),
              "deadlock in dataflow region 'top'(.|\n)*process 'fork' writes stream 'fork_to_join', which is FULL \\(depth 1\\)");
  EXPECT_EXIT(simulate<2>(mcpl_hls_sim::concurrent), testing::ExitedWithCode(1),
              "process 'batch' reads stream 'fork_to_batch', which is EMPTY");
}

void reads_one_too_many(hls::stream<token>& in, hls::stream<token>& out) {
  for (int i = 0; i <= N; ++i) out.write(in.read());
}
void bad_top(hls::stream<token>& in, hls::stream<token>& out) {
  MCPL_DATAFLOW_BEGIN(bad_top);
  MCPL_DATAFLOW_CALL(reads_one_too_many, in, out);
  MCPL_DATAFLOW_END;
}
void run_bad_top(mcpl_hls_sim::mode m) {
  mcpl_hls_sim::set_mode(m);
  hls::stream<token> in("in"), out("out");
  for (int i = 0; i < N; ++i) in.write(token(i));
  bad_top(in, out);
}

TEST(HlsStream, AReadOfAnEmptyStreamIsAnErrorNamingStreamAndProcess) {
  EXPECT_EXIT(run_bad_top(mcpl_hls_sim::sequential), testing::ExitedWithCode(1),
              "hls::stream 'in' is read while empty, by process 'reads_one_too_many'");
  // Concurrently the same read blocks for ever: the deadlock check names it.
  EXPECT_EXIT(run_bad_top(mcpl_hls_sim::concurrent), testing::ExitedWithCode(1),
              "process 'reads_one_too_many' reads stream 'in', which is EMPTY");
}

void writes_two_more(hls::stream<token>& in, hls::stream<token>& out) {
  for (int i = 0; i < N; ++i) out.write(in.read());
}
TEST(HlsStream, LeftoverDataIsReportedWithTheStreamsName) {
  mcpl_hls_sim::set_mode(mcpl_hls_sim::sequential);
  mcpl_hls_sim::reset_leftovers();
  testing::internal::CaptureStderr();
  {
    hls::stream<token> in("left_in"), out("left_out");
    for (int i = 0; i < N + 2; ++i) in.write(token(i));
    writes_two_more(in, out);
    for (int i = 0; i < N; ++i) (void)out.read();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(mcpl_hls_sim::leftover_streams(), 1);
  EXPECT_NE(err.find("hls::stream 'left_in' contains leftover data (2 tokens)"), std::string::npos) << err;
}

TEST(HlsStream, NonBlockingCallsSeeTheDepthInConcurrentMode) {
  mcpl_hls_sim::set_mode(mcpl_hls_sim::concurrent);
  hls::stream<token> unbounded("tb");  // the testbench's streams are not bounded
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(unbounded.write_nb(token(i)));
  EXPECT_EQ(unbounded.size(), 10u);
  token t;
  while (unbounded.read_nb(t)) {
  }
  EXPECT_TRUE(unbounded.empty());
  mcpl_hls_sim::set_mode(mcpl_hls_sim::sequential);
}

}  // namespace
}  // namespace mcpl::hw_test

// MCPL_HLS_SIM names the mode for a testbench that does not set one: a value that is neither
// mode stops the program with one message naming the variable and the choices. The death test
// re-executes the program, so the mode is read afresh from the environment there.
TEST(HlsStream, AnUnknownModeInTheEnvironmentIsRefused) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  setenv("MCPL_HLS_SIM", "parallel", 1);
  EXPECT_EXIT((void)mcpl_hls_sim::current_mode(), testing::ExitedWithCode(1),
              "csim: error: MCPL_HLS_SIM is 'parallel': expected 'sequential' or 'concurrent'");
  unsetenv("MCPL_HLS_SIM");
}
