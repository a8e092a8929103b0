#pragma once
// What the C++14 checks of tests/hw share (compiled without exceptions, so no GoogleTest): a
// check that counts what is wrong, and a fixed sequence of draws for kernels that take an engine.
#include <stdio.h>

namespace mcpl_cxx14 {

// Prints `what` and counts it when `ok` is false.
inline void expect(int& failures, bool ok, const char* what) {
  if (!ok) {
    printf("wrong: %s\n", what);
    ++failures;
  }
}

// The same draws for every number type: an LCG, uniform in [0, 1), "normal" uniform in [-1, 1).
struct Script {
  unsigned state;
  double uniform() {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0;
  }
  double normal() { return 2.0 * uniform() - 1.0; }
};

}  // namespace mcpl_cxx14
