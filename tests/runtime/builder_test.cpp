// The graph builder rejects bad wiring with a message that names both ends.
#include <gtest/gtest.h>

#include "test_processes.hpp"

namespace mcpl::test {
namespace {

struct FloatSink : Process {
  In<float> in{this, "in"};
  Task run() override {
    while (co_await in.read()) {
    }
  }
};

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const GraphError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "message: " << (text)

TEST(Builder, RejectsATypeMismatchNamingBothEndsAndBothTypes) {
  GraphBuilder b("types");
  b.add<Counter<std::int64_t>>("src", 1);
  b.add<FloatSink>("sink");
  const std::string m = error_of([&] { b.connect("src.out", "sink.in"); });
  EXPECT_HAS(m, "'src.out'");
  EXPECT_HAS(m, "'sink.in'");
  EXPECT_HAS(m, "type mismatch");
  EXPECT_HAS(m, "long");
  EXPECT_HAS(m, "float");
}

TEST(Builder, RejectsAnUnconnectedPortAtBuild) {
  GraphBuilder b("open");
  std::vector<std::int64_t> got;
  auto& src = b.add<Counter<>>("src", 1);
  auto& mid = b.add<PassThrough<>>("mid");
  b.add<Collector<>>("dst", &got);
  b.connect(src.out, mid.in);
  const std::string m = error_of([&] { (void)std::move(b).build(); });
  EXPECT_HAS(m, "'mid.out'");
  EXPECT_HAS(m, "'dst.in'");
  EXPECT_HAS(m, "not connected");
}

TEST(Builder, RejectsASecondConsumerOfAChannel) {
  GraphBuilder b("fanout");
  std::vector<std::int64_t> a, c;
  auto& src = b.add<Counter<>>("src", 1);
  auto& d1 = b.add<Collector<>>("d1", &a);
  auto& d2 = b.add<Collector<>>("d2", &c);
  b.connect(src.out, d1.in);
  const std::string m = error_of([&] { b.connect(src.out, d2.in); });
  EXPECT_HAS(m, "'src.out'");
  EXPECT_HAS(m, "'d2.in'");
  EXPECT_HAS(m, "already feeds 'd1.in'");
}

TEST(Builder, RejectsASecondProducerOfAChannel) {
  GraphBuilder b("fanin");
  std::vector<std::int64_t> a;
  auto& s1 = b.add<Counter<>>("s1", 1);
  auto& s2 = b.add<Counter<>>("s2", 1);
  auto& d = b.add<Collector<>>("d", &a);
  b.connect(s1.out, d.in);
  const std::string m = error_of([&] { b.connect(s2.out, d.in); });
  EXPECT_HAS(m, "'s2.out'");
  EXPECT_HAS(m, "'d.in'");
  EXPECT_HAS(m, "already fed by 's1.out'");
}

TEST(Builder, RejectsUnknownProcessesAndPorts) {
  GraphBuilder b("names");
  std::vector<std::int64_t> a;
  b.add<Counter<>>("src", 1);
  b.add<Collector<>>("dst", &a);
  std::string m = error_of([&] { b.connect("nosuch.out", "dst.in"); });
  EXPECT_HAS(m, "no process named 'nosuch'");
  m = error_of([&] { b.connect("src.output", "dst.in"); });
  EXPECT_HAS(m, "process 'src' has no output port 'output'");
  EXPECT_HAS(m, "out");  // lists the ports it has
  m = error_of([&] { b.connect("src.out", "dst.out"); });
  EXPECT_HAS(m, "'dst' has no input port 'out'");
  m = error_of([&] { b.connect("dst.in", "src.out"); });
  EXPECT_HAS(m, "'dst.in' is an input port");
  m = error_of([&] { b.connect("src", "dst.in"); });
  EXPECT_HAS(m, "process.port");
}

TEST(Builder, RejectsDuplicateAndMalformedNamesAndZeroDepth) {
  GraphBuilder b("dups");
  std::vector<std::int64_t> a;
  auto& src = b.add<Counter<>>("src", 1);
  auto& dst = b.add<Collector<>>("dst", &a);
  EXPECT_HAS(error_of([&] { b.add<Counter<>>("src", 1); }), "already exists");
  EXPECT_HAS(error_of([&] { b.add<Counter<>>("a.b", 1); }), "may not contain '.'");
  EXPECT_HAS(error_of([&] { b.connect(src.out, dst.in, 0); }), "depth must be at least 1");
}

TEST(Builder, RejectsAFunctionProcessWithoutBody) {
  GraphBuilder b("nobody");
  b.add<FnProcess>("lazy");
  EXPECT_HAS(error_of([&] { (void)std::move(b).build(); }), "'lazy' has no body");
}

TEST(Builder, ConnectsByNameAndFindsChannelsByEitherEnd) {
  GraphBuilder b("byname");
  std::vector<std::int64_t> a;
  b.add<Counter<>>("src", 4);
  b.add<Collector<>>("dst", &a);
  ChannelBase& c = b.connect("src.out", "dst.in", 3);
  EXPECT_EQ(c.name(), "src.out -> dst.in");
  EXPECT_EQ(c.depth(), 3u);
  Graph g = std::move(b).build();
  EXPECT_EQ(&g.channel_at("dst.in"), &g.channel_at("src.out"));
  EXPECT_EQ(&g.channel("src.out -> dst.in"), &c);
  ASSERT_TRUE(run(g).ok());
  EXPECT_EQ(a.size(), 4u);
}

}  // namespace
}  // namespace mcpl::test
