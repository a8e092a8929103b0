// SystemC's runtime-sized fixed-point types as the oracle of ours: the same quantisation and
// overflow modes, an independent implementation. Values are compared bit for bit.
#pragma once

#define SC_INCLUDE_FX
#include <systemc>

#include <cstdint>
#include <string>

#include "ap_fixed.h"

namespace mcpl::hw_test {

inline sc_dt::sc_q_mode sc_mode(ap_q_mode q) {
  switch (q) {
    case AP_RND: return sc_dt::SC_RND;
    case AP_RND_ZERO: return sc_dt::SC_RND_ZERO;
    case AP_RND_MIN_INF: return sc_dt::SC_RND_MIN_INF;
    case AP_RND_INF: return sc_dt::SC_RND_INF;
    case AP_RND_CONV: return sc_dt::SC_RND_CONV;
    case AP_TRN: return sc_dt::SC_TRN;
    case AP_TRN_ZERO: return sc_dt::SC_TRN_ZERO;
  }
  return sc_dt::SC_TRN;
}
inline sc_dt::sc_o_mode sc_mode(ap_o_mode o) {
  switch (o) {
    case AP_SAT: return sc_dt::SC_SAT;
    case AP_SAT_ZERO: return sc_dt::SC_SAT_ZERO;
    case AP_SAT_SYM: return sc_dt::SC_SAT_SYM;
    case AP_WRAP: return sc_dt::SC_WRAP;
    case AP_WRAP_SM: return sc_dt::SC_WRAP_SM;
  }
  return sc_dt::SC_WRAP;
}

const char* name(ap_q_mode q);
const char* name(ap_o_mode o);

// The low 128 bits of a W-bit value, as two words.
struct Bits {
  std::uint64_t lo = 0, hi = 0;
  bool operator==(const Bits&) const = default;
};
inline std::string to_string(const Bits& b) {
  char s[64];
  std::snprintf(s, sizeof s, "0x%016llx%016llx", static_cast<unsigned long long>(b.hi),
                static_cast<unsigned long long>(b.lo));
  return s;
}

inline Bits bits_of(const sc_dt::sc_fxnum& x, int w) {
  Bits b;
  const int lo_top = w < 64 ? w : 64;
  b.lo = x.range(lo_top - 1, 0).to_uint64();
  if (w > 64) b.hi = x.range(w - 1, 64).to_uint64();
  return b;
}

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
Bits bits_of(const ap_fixed_base<W, I, S, Q, O, N>& x) {
  Bits b;
  const std::uint64_t lo_mask = W >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << W) - 1;
  b.lo = x.V.w[0] & lo_mask;
  if constexpr (W > 64) {
    const std::uint64_t hi_mask = W >= 128 ? ~std::uint64_t{0} : (std::uint64_t{1} << (W - 64)) - 1;
    b.hi = x.V.w[1] & hi_mask;
  }
  return b;
}

// What SystemC makes of a value (any SystemC source) in the format W, I, S, Q, O, N.
template <class Source>
Bits systemc(const Source& v, int w, int i, bool s, ap_q_mode q, ap_o_mode o, int n) {
  if (s) return bits_of(sc_dt::sc_fix(v, w, i, sc_mode(q), sc_mode(o), n), w);
  return bits_of(sc_dt::sc_ufix(v, w, i, sc_mode(q), sc_mode(o), n), w);
}

}  // namespace mcpl::hw_test
