// The dataflow rules of hw/lower on regions that break one each: every break is named with its
// rule and the stream, argument or process; the region the pose lowering writes breaks none.
#include <gtest/gtest.h>

#include <sstream>

#include "mcpl/hw/dataflow.hpp"

namespace mcpl::hw {
namespace {

using Dir = Port::Dir;

// source -> work -> sink over two streams, reading memory `in` and writing memory `out`.
Region chain() {
  Region r;
  r.top = "top";
  r.arguments = {{"n", "int", Argument::Kind::scalar, 1, "", ""},
                 {"in", "float", Argument::Kind::memory_in, 8, "gmem", "in"},
                 {"out", "float", Argument::Kind::memory_out, 8, "gmem", "out"}};
  r.streams = {{"a", "float", 2, ""}, {"b", "float", 4, ""}};
  r.processes = {{"source", "source", {{"n", Dir::in, 0}, {"in", Dir::in, 0}, {"a", Dir::out, 8}}},
                 {"work", "work", {{"a", Dir::in, 8}, {"b", Dir::out, 8}}},
                 {"sink", "sink", {{"n", Dir::in, 0}, {"b", Dir::in, 8}, {"out", Dir::out, 0}}}};
  return r;
}

std::string broken(const Region& r) {
  std::ostringstream s;
  for (const Violation& v : check_dataflow(r)) s << v.rule << ": " << v.what << "\n";
  return s.str();
}

TEST(DataflowRules, ACanonicalRegionPasses) {
  EXPECT_EQ(broken(chain()), "");
  EXPECT_NO_THROW(require_dataflow(chain()));
}

TEST(DataflowRules, AStreamWithTwoConsumersIsNamed) {
  Region r = chain();
  r.processes[2].ports.push_back({"a", Dir::in, 8});
  const std::string b = broken(r);
  EXPECT_NE(b.find("single-producer-consumer: stream 'a' has 1 producer(s) and 2 consumer(s)"), std::string::npos) << b;
  EXPECT_NE(b.find("read by 'sink'"), std::string::npos) << b;
}

TEST(DataflowRules, FeedbackInsideTheRegionIsRefused) {
  Region r = chain();
  r.streams.push_back({"back", "float", 2, ""});
  r.processes[2].ports.push_back({"back", Dir::out, 8});
  r.processes[0].ports.push_back({"back", Dir::in, 8});
  const std::string b = broken(r);
  EXPECT_NE(b.find("forward: stream 'back' runs from 'sink' back to 'source'"), std::string::npos) << b;
  EXPECT_THROW(require_dataflow(r), DataflowError);
}

TEST(DataflowRules, UnequalRatesAreRefused) {
  Region r = chain();
  r.processes[1].ports[1].tokens = 7;
  EXPECT_NE(broken(r).find("static rates: stream 'b': 'work' writes 7 token(s) a call, 'sink' reads 8"), std::string::npos) << broken(r);
}

TEST(DataflowRules, AMemoryHasOneProcessInItsDirection) {
  Region r = chain();
  r.processes[1].ports.push_back({"in", Dir::in, 0});
  EXPECT_NE(broken(r).find("memory 'in' is accessed by 2 processes"), std::string::npos) << broken(r);
  Region w = chain();
  w.processes[2].ports[2].dir = Dir::in;
  EXPECT_NE(broken(w).find("memory 'out' is an output but process 'sink' reads it"), std::string::npos) << broken(w);
  Region s = chain();
  s.processes[0].ports[0].dir = Dir::out;
  EXPECT_NE(broken(s).find("argument 'n' is an input; process 'source' writes it"), std::string::npos) << broken(s);
}

TEST(DataflowRules, DepthNamesAndUnknownPorts) {
  Region r = chain();
  r.streams[1].depth = 0;
  r.processes[1].ports.push_back({"nowhere", Dir::in, 0});
  const std::string b = broken(r);
  EXPECT_NE(b.find("depth: stream 'b' has depth 0"), std::string::npos) << b;
  EXPECT_NE(b.find("process 'work' uses 'nowhere', which is neither a stream nor an argument"), std::string::npos) << b;
}

TEST(DataflowRules, TheTopFunctionHasThePragmas) {
  std::ostringstream os;
  write_top(chain(), "processes.h", os);
  const std::string t = os.str();
  EXPECT_NE(t.find("#pragma HLS DATAFLOW"), std::string::npos);
  EXPECT_NE(t.find("hls::stream<float, 4> b(\"b\");"), std::string::npos);
  EXPECT_NE(t.find("#pragma HLS STREAM variable=b depth=4"), std::string::npos);
  EXPECT_NE(t.find("#pragma HLS INTERFACE m_axi port=in bundle=gmem depth=8"), std::string::npos);
  EXPECT_NE(t.find("MCPL_DATAFLOW_CALL(work, a, b);"), std::string::npos);
  EXPECT_EQ(c_identifier("a->b/belief_unary/0"), "a_b__belief_unary__0");
}

}  // namespace
}  // namespace mcpl::hw
