// Compiled with -std=c++14 -fno-exceptions -fno-rtti -pedantic: the HLS headers as an HLS
// tool's front end sees them. Checks a few results so that the program means something when
// it runs, and returns 1 on the first wrong one.
#include <stdio.h>

#include "cxx14_checks.hpp"

#include "ap_fixed.h"
#include "ap_int.h"
#include "mcpl/numeric/traits.hpp"

namespace {

int failures = 0;
void expect(bool ok, const char* what) { mcpl_cxx14::expect(failures, ok, what); }

template <int W, int I>
ap_fixed<W, I> dot3(const ap_fixed<W, I> a[3], const ap_fixed<W, I> b[3]) {
  ap_fixed<2 * W + 2, 2 * I + 2> acc = 0;
  for (int i = 0; i < 3; ++i) acc += a[i] * b[i];
  return acc;
}

}  // namespace

int main() {
  const ap_fixed<16, 4> a[3] = {0.5, -1.25, 2.0};
  const ap_fixed<16, 4> b[3] = {4.0, 2.0, 0.125};
  expect(dot3(a, b).to_double() == -0.25, "dot product");
  const ap_ufixed<12, 2, AP_RND, AP_SAT> depth = 0.7515;  // 769.536 LSBs
  expect(depth.to_double() == 0.751953125, "12-bit depth rounds to nearest");
  const ap_uint<12> counter = 4095;
  expect((counter + 1).to_uint() == 4096 && ap_uint<12>(counter + 1) == 0, "widening and wrap");
  const ap_int<33> s = ap_int<8>(-100) * 3;
  expect(s.to_int() == -300, "native operand");
  typedef ap_fixed<16, 4, AP_RND, AP_SAT> P;
  expect(mcpl::numeric::exp(P(0)).to_double() == 1.0 && mcpl::numeric::sqrt(P(2.25)).to_double() == 1.5,
         "fixed-point maths through the traits");
  expect(mcpl::numeric::sqrt(2.25) == 1.5, "double maths through the traits");
  if (failures == 0) printf("ok: the HLS headers compile and compute as C++14 without exceptions or RTTI\n");
  return failures ? 1 : 0;
}
