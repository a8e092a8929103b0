// ap_[u]fixed conversions against SystemC's sc_fix: every quantisation and overflow mode,
// exhaustively on small formats, from fixed-point and double sources. Apart from the other
// ap_fixed tests so that the trees compile them on two cores at once (minutes of instantiations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "oracle.hpp"

namespace mcpl::hw_test {

namespace {

// Every value of three source formats: fraction bits 5, -2 (the LSB is 4) and 11.
template <class F>
void for_each_source(F&& f) {
  for (int v = -256; v < 256; ++v) {
    ap_fixed<9, 4> x;
    x.V = ap_detail::words_of<1>(v);
    f(x);
  }
  for (int v = 0; v < 128; ++v) {
    ap_ufixed<7, 9> x;
    x.V = ap_detail::words_of<1>(v);
    f(x);
  }
  for (int v = -512; v < 512; ++v) {
    ap_fixed<10, -1> x;
    x.V = ap_detail::words_of<1>(v);
    f(x);
  }
}

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
void conversions_match_systemc(int& failures) {
  for_each_source([&](const auto& src) {
    if (failures >= 5) return;
    const double x = src.to_double();  // exact: at most 11 significant bits
    const Bits want = systemc(x, W, I, S, Q, O, N);
    const ap_fixed_base<W, I, S, Q, O, N> from_fixed(src), from_double(x);
    if (bits_of(from_fixed) != want || bits_of(from_double) != want) {
      ++failures;
      ADD_FAILURE() << "ap_" << (S ? "" : "u") << "fixed<" << W << "," << I << "," << name(Q) << ","
                    << name(O) << "," << N << ">(" << x << "): from fixed " << to_string(bits_of(from_fixed))
                    << ", from double " << to_string(bits_of(from_double)) << ", SystemC " << to_string(want);
    }
  });
}

template <int W, int I, bool S, ap_q_mode Q>
void every_overflow_mode(int& failures) {
  conversions_match_systemc<W, I, S, Q, AP_SAT, 0>(failures);
  conversions_match_systemc<W, I, S, Q, AP_SAT_ZERO, 0>(failures);
  conversions_match_systemc<W, I, S, Q, AP_SAT_SYM, 0>(failures);
  conversions_match_systemc<W, I, S, Q, AP_WRAP, 0>(failures);
  if constexpr (W >= 2) conversions_match_systemc<W, I, S, Q, AP_WRAP, 1>(failures);
  if constexpr (W >= 3) conversions_match_systemc<W, I, S, Q, AP_WRAP, 2>(failures);
  if constexpr (S) conversions_match_systemc<W, I, S, Q, AP_WRAP_SM, 0>(failures);
  if constexpr (S && W >= 2) conversions_match_systemc<W, I, S, Q, AP_WRAP_SM, 1>(failures);
  if constexpr (S && W >= 3) conversions_match_systemc<W, I, S, Q, AP_WRAP_SM, 2>(failures);
}

template <int W, int I, bool S>
void every_mode() {
  int failures = 0;
  [&]<std::size_t... q>(std::index_sequence<q...>) {
    (every_overflow_mode<W, I, S, static_cast<ap_q_mode>(q)>(failures), ...);
  }(std::make_index_sequence<7>{});
}

}  // namespace

// Target formats around the sources' ranges: narrower, wider, I > W, I < 0, one bit.
// The sanitizer trees build a subset (MCPL_HW_FEWER_FORMATS): every instantiation is a few
// hundred functions, and the conversions are plain integer code that the Release tree tests.
TEST(FixedConversion, Signed_4_2) { every_mode<4, 2, true>(); }
TEST(FixedConversion, Signed_3_5) { every_mode<3, 5, true>(); }
TEST(FixedConversion, Signed_1_1) { every_mode<1, 1, true>(); }
TEST(FixedConversion, Unsigned_4_2) { every_mode<4, 2, false>(); }
#ifndef MCPL_HW_FEWER_FORMATS
TEST(FixedConversion, Signed_5_0) { every_mode<5, 0, true>(); }
TEST(FixedConversion, Signed_6_m2) { every_mode<6, -2, true>(); }
TEST(FixedConversion, Signed_12_6) { every_mode<12, 6, true>(); }
TEST(FixedConversion, Unsigned_5_7) { every_mode<5, 7, false>(); }
TEST(FixedConversion, Unsigned_2_m3) { every_mode<2, -3, false>(); }
#endif

}  // namespace mcpl::hw_test
