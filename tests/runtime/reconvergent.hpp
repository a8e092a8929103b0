#pragma once
// The reconvergent fork-join that deadlock_test.cpp (diagnosis, growing full channels) and
// fifo_sizing_test.cpp (recording, sizing a real run) both build.
//
// fork writes every token first to `short` (straight to join), then to `long` (through batch,
// which reads K tokens before it writes any). join reads the long branch first. While batch
// gathers its K tokens, join waits on `long`, so `short` must hold K tokens: with depth K-1 the
// fork blocks on a FULL short branch, batch and join wait on EMPTY ones.
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "test_processes.hpp"

namespace mcpl::test {

constexpr int K = 6;      // batch size: the depth the short branch needs
constexpr int N = 3 * K;  // tokens

struct Fork : Process {
  Out<int> shortcut{this, "short"};
  Out<int> long_in{this, "long"};
  Task run() override {
    for (int i = 0; i < N; ++i) {
      co_await shortcut.write(i);
      co_await long_in.write(i);
    }
  }
};
struct Batch : Process {
  In<int> in{this, "in"};
  Out<int> out{this, "out"};
  Task run() override {
    std::vector<int> buf;
    for (;;) {
      auto v = co_await in.read();
      if (v) buf.push_back(*v);
      if (buf.size() == static_cast<std::size_t>(K) || (!v && !buf.empty())) {
        for (int x : buf) co_await out.write(x);
        buf.clear();
      }
      if (!v) break;
    }
  }
};
// Checks that both branches deliver the same token; with `per_token` busy work for each (so
// that the join is the slow end).
struct Join : Process {
  In<int> longer{this, "long"};
  In<int> shorter{this, "short"};
  std::vector<int>* got;
  std::chrono::nanoseconds per_token{0};
  explicit Join(std::vector<int>* g, std::chrono::nanoseconds cost = {}) : got(g), per_token(cost) {}
  Task run() override {
    for (;;) {
      auto a = co_await longer.read();
      if (!a) break;
      auto b = co_await shorter.read();
      if (!b || *a != *b) throw std::runtime_error("join out of step");
      co_await work_for(per_token);
      got->push_back(*a);
    }
  }
};

// depths: fork.short -> join.short, fork.long -> batch.in, batch.out -> join.long. The join
// appends every token it joined to `got`.
inline Graph reconvergent(const std::vector<std::size_t>& depths, std::vector<int>* got,
                          std::chrono::nanoseconds join_work = {}) {
  GraphBuilder b("reconvergent");
  auto& f = b.add<Fork>("fork");
  auto& l = b.add<Batch>("batch");
  auto& j = b.add<Join>("join", got, join_work);
  b.connect(f.shortcut, j.shorter, depths.at(0));
  b.connect(f.long_in, l.in, depths.at(1));
  b.connect(l.out, j.longer, depths.at(2));
  return std::move(b).build();
}

}  // namespace mcpl::test
