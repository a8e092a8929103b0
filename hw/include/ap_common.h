// The core shared by ap_int.h and ap_fixed.h: the quantisation and overflow modes, and a
// fixed-width two's-complement integer held in 64-bit words.
//
// Our own implementation of the Vitis HLS arbitrary-precision API (names, defaults, widening
// rules, modes), so that the kernels compile and compute the same bits here, where Vitis is
// not installed, as in a Vitis C simulation. C++14, header-only, no heap, no exceptions.
//
// Representation: a W-bit value lives in N = ceil(W / 64) words, least significant first, and
// the bits above W in the top word always hold its extension (the sign bit's copies for a
// signed type, zeros for an unsigned one). Every operation re-establishes that, so compares
// and conversions read whole words, and a value of at most 64 bits is one native integer.
#ifndef MCPL_AP_COMMON_H
#define MCPL_AP_COMMON_H

#include <stdint.h>

#define AP_MAX(a, b) ((a) > (b) ? (a) : (b))
#define AP_MIN(a, b) ((a) < (b) ? (a) : (b))

// Quantisation (what happens to the bits dropped below the LSB) and overflow (what happens
// when the value does not fit), applied on construction and assignment, as in Vitis.
enum ap_q_mode {
  AP_RND,          // round to nearest, ties toward plus infinity
  AP_RND_ZERO,     // round to nearest, ties toward zero
  AP_RND_MIN_INF,  // round to nearest, ties toward minus infinity
  AP_RND_INF,      // round to nearest, ties away from zero
  AP_RND_CONV,     // round to nearest, ties to even
  AP_TRN,          // truncate toward minus infinity (the default)
  AP_TRN_ZERO      // truncate toward zero
};
enum ap_o_mode {
  AP_SAT,       // saturate to the largest or smallest value
  AP_SAT_ZERO,  // an overflow gives zero
  AP_SAT_SYM,   // saturate symmetrically: the smallest value of a signed type is -MAX
  AP_WRAP,      // keep the low bits (the default); with N > 0 the N top bits saturate
  AP_WRAP_SM    // sign-magnitude wrap: the sign is kept, the magnitude wraps
};

// GCC and Clang give a native 128-bit integer on 64-bit targets: two-word products and
// quotients then take one instruction instead of a loop over bits. The results are the same
// bits either way (the loops stay as the fallback, and hw_fixed_tests compare the two).
#if defined(__SIZEOF_INT128__) && !defined(MCPL_AP_NO_INT128)
#define MCPL_AP_INT128 1
#else
#define MCPL_AP_INT128 0
#endif

// The conversion every operation ends in is forced inline: called, it costs more than it does.
#if defined(__GNUC__)
#define MCPL_AP_INLINE inline __attribute__((always_inline))
#else
#define MCPL_AP_INLINE inline
#endif

namespace ap_detail {

#if MCPL_AP_INT128
__extension__ typedef unsigned __int128 u128;
#endif

template <int W>
struct nwords {
  enum { value = W <= 0 ? 1 : (W + 63) / 64 };
};

// N words, least significant first. Arithmetic is modulo 2^(64 N); callers normalise.
template <int N>
struct words {
  uint64_t w[N];
};

template <int N>
MCPL_AP_INLINE words<N> zero_words() {
  words<N> r;
  for (int i = 0; i < N; ++i) r.w[i] = 0;
  return r;
}

template <int N>
MCPL_AP_INLINE bool top_bit(const words<N>& a) {
  return (a.w[N - 1] >> 63) != 0;
}

// Makes the bits above W the extension of bit W-1 (signed) or zeros (unsigned).
template <int W, bool S, int N>
MCPL_AP_INLINE void normalize(words<N>& a) {
  const int top = W - 64 * (N - 1);  // bits of the top word that belong to the value: 1..64
  if (top >= 64) return;
  const uint64_t mask = ~uint64_t(0) >> (64 - top);
  uint64_t t = a.w[N - 1] & mask;
  if (S && ((t >> (top - 1)) & 1)) t |= ~mask;
  a.w[N - 1] = t;
}

// Widens or narrows a normalised value; the new words hold the old value's extension.
template <int N2, int N1>
MCPL_AP_INLINE words<N2> resize(const words<N1>& a, bool negative) {
  words<N2> r;
  const uint64_t fill = negative ? ~uint64_t(0) : 0;
  for (int i = 0; i < N2; ++i) r.w[i] = i < N1 ? a.w[i] : fill;
  return r;
}

template <int N>
MCPL_AP_INLINE words<N> add(const words<N>& a, const words<N>& b) {
  words<N> r;
  uint64_t carry = 0;
  for (int i = 0; i < N; ++i) {
    const uint64_t s = a.w[i] + b.w[i];
    const uint64_t c1 = s < a.w[i];
    r.w[i] = s + carry;
    carry = c1 | (r.w[i] < s);
  }
  return r;
}

template <int N>
MCPL_AP_INLINE words<N> bit_not(const words<N>& a) {
  words<N> r;
  for (int i = 0; i < N; ++i) r.w[i] = ~a.w[i];
  return r;
}

template <int N>
MCPL_AP_INLINE words<N> from_u64(uint64_t v) {
  words<N> r = zero_words<N>();
  r.w[0] = v;
  return r;
}

template <int N>
MCPL_AP_INLINE words<N> negate(const words<N>& a) {
  return add(bit_not(a), from_u64<N>(1));
}

template <int N>
MCPL_AP_INLINE words<N> sub(const words<N>& a, const words<N>& b) {
  return add(a, negate(b));
}

// The low N words of a * b (the same bits for signed and unsigned operands), by 32-bit limbs:
// the fallback, and the reference the native path is tested against.
template <int N>
inline words<N> mul_loop(const words<N>& a, const words<N>& b) {
  uint32_t x[2 * N], y[2 * N], z[2 * N];
  for (int i = 0; i < N; ++i) {
    x[2 * i] = uint32_t(a.w[i]);
    x[2 * i + 1] = uint32_t(a.w[i] >> 32);
    y[2 * i] = uint32_t(b.w[i]);
    y[2 * i + 1] = uint32_t(b.w[i] >> 32);
  }
  for (int i = 0; i < 2 * N; ++i) z[i] = 0;
  for (int i = 0; i < 2 * N; ++i) {
    uint64_t carry = 0;
    for (int j = 0; i + j < 2 * N; ++j) {
      const uint64_t t = uint64_t(x[i]) * y[j] + z[i + j] + carry;
      z[i + j] = uint32_t(t);
      carry = t >> 32;
    }
  }
  words<N> r;
  for (int i = 0; i < N; ++i) r.w[i] = uint64_t(z[2 * i]) | (uint64_t(z[2 * i + 1]) << 32);
  return r;
}

// The low N words of a * b (the same bits for signed and unsigned operands).
template <int N>
inline words<N> mul(const words<N>& a, const words<N>& b) {
  if (N == 1) return from_u64<N>(a.w[0] * b.w[0]);
#if MCPL_AP_INT128
  if (N == 2) {
    const u128 p = ((u128(a.w[N - 1]) << 64) | a.w[0]) * ((u128(b.w[N - 1]) << 64) | b.w[0]);
    words<N> r;
    r.w[0] = uint64_t(p);
    r.w[N - 1] = uint64_t(p >> 64);
    return r;
  }
#endif
  return mul_loop(a, b);
}

template <int N>
MCPL_AP_INLINE words<N> shl(const words<N>& a, int k) {
  if (k <= 0) return a;
  if (k >= 64 * N) return zero_words<N>();
  words<N> r;
  const int ws = k / 64, bs = k % 64;
  for (int i = N - 1; i >= 0; --i) {
    const int j = i - ws;
    uint64_t v = j >= 0 ? a.w[j] << bs : 0;
    if (bs && j - 1 >= 0) v |= a.w[j - 1] >> (64 - bs);
    r.w[i] = v;
  }
  return r;
}

// Right shift filling with copies of `negative` (arithmetic) or zeros (logical).
template <int N>
MCPL_AP_INLINE words<N> shr(const words<N>& a, int k, bool negative) {
  if (k <= 0) return a;
  const uint64_t fill = negative ? ~uint64_t(0) : 0;
  if (k >= 64 * N) {
    words<N> r;
    for (int i = 0; i < N; ++i) r.w[i] = fill;
    return r;
  }
  words<N> r;
  const int ws = k / 64, bs = k % 64;
  for (int i = 0; i < N; ++i) {
    const int j = i + ws;
    const uint64_t lo = j < N ? a.w[j] : fill;
    const uint64_t hi = j + 1 < N ? a.w[j + 1] : fill;
    r.w[i] = bs ? (lo >> bs) | (hi << (64 - bs)) : lo;
  }
  return r;
}

template <int N>
MCPL_AP_INLINE bool is_zero(const words<N>& a) {
  for (int i = 0; i < N; ++i)
    if (a.w[i]) return false;
  return true;
}

template <int N>
MCPL_AP_INLINE bool equal(const words<N>& a, const words<N>& b) {
  for (int i = 0; i < N; ++i)
    if (a.w[i] != b.w[i]) return false;
  return true;
}

// a < b for values held as N-word two's complement (signed) or plain binary (unsigned).
template <int N>
MCPL_AP_INLINE bool less(const words<N>& a, const words<N>& b, bool is_signed) {
  if (is_signed && top_bit(a) != top_bit(b)) return top_bit(a);
  for (int i = N - 1; i >= 0; --i)
    if (a.w[i] != b.w[i]) return a.w[i] < b.w[i];
  return false;
}

template <int N>
MCPL_AP_INLINE bool test_bit(const words<N>& a, int i) {
  if (i < 0 || i >= 64 * N) return false;
  return (a.w[i / 64] >> (i % 64)) & 1;
}

template <int N>
inline void assign_bit(words<N>& a, int i, bool v) {
  const uint64_t m = uint64_t(1) << (i % 64);
  if (v) a.w[i / 64] |= m;
  else a.w[i / 64] &= ~m;
}

// True when a bit below position i is set (the "sticky" bit of rounding).
template <int N>
MCPL_AP_INLINE bool any_below(const words<N>& a, int i) {
  if (i <= 0) return false;
  if (i >= 64 * N) return !is_zero(a);
  for (int j = 0; j < i / 64; ++j)
    if (a.w[j]) return true;
  const int b = i % 64;
  return b && (a.w[i / 64] & ((uint64_t(1) << b) - 1)) != 0;
}

// Position of the highest set bit plus one (0 for zero), of an unsigned value.
template <int N>
MCPL_AP_INLINE int bit_length(const words<N>& a) {
  for (int i = N - 1; i >= 0; --i)
    if (a.w[i]) {
#if defined(__GNUC__)
      return 64 * i + 64 - __builtin_clzll(a.w[i]);
#else
      int n = 64;
      while (!((a.w[i] >> (n - 1)) & 1)) --n;
      return 64 * i + n;
#endif
    }
  return 0;
}

// Unsigned a / b and a % b of a nonzero b, by restoring division: the fallback, and the
// reference the native path is tested against.
template <int N>
inline void udivmod_loop(const words<N>& a, const words<N>& b, words<N>& q, words<N>& r) {
  q = zero_words<N>();
  r = zero_words<N>();
  // Restoring division from a's highest set bit (the quotient's bits above it are zero).
  for (int i = bit_length(a) - 1; i >= 0; --i) {
    r = shl(r, 1);
    r.w[0] |= test_bit(a, i) ? 1 : 0;
    if (!less(r, b, false)) {
      r = sub(r, b);
      assign_bit(q, i, true);
    }
  }
}

// Unsigned a / b and a % b. Division by zero gives all ones and a, as a restoring divider
// does; Vitis leaves it undefined.
template <int N>
inline void udivmod(const words<N>& a, const words<N>& b, words<N>& q, words<N>& r) {
  if (N == 1) {
    if (b.w[0] == 0) {
      q.w[0] = ~uint64_t(0);
      r.w[0] = a.w[0];
      return;
    }
    q.w[0] = a.w[0] / b.w[0];
    r.w[0] = a.w[0] % b.w[0];
    return;
  }
  if (is_zero(b)) {
    for (int i = 0; i < N; ++i) q.w[i] = ~uint64_t(0);
    r = a;
    return;
  }
#if MCPL_AP_INT128
  if (N == 2) {
    const u128 x = (u128(a.w[N - 1]) << 64) | a.w[0], y = (u128(b.w[N - 1]) << 64) | b.w[0];
    const u128 qq = x / y, rr = x % y;
    q.w[0] = uint64_t(qq);
    q.w[N - 1] = uint64_t(qq >> 64);
    r.w[0] = uint64_t(rr);
    r.w[N - 1] = uint64_t(rr >> 64);
    return;
  }
#endif
  udivmod_loop(a, b, q, r);
}

// Signed (truncating toward zero, as C) or unsigned division of normalised values.
template <int N>
inline void divmod(const words<N>& a, const words<N>& b, bool is_signed, words<N>& q, words<N>& r) {
  const bool na = is_signed && top_bit(a), nb = is_signed && top_bit(b);
  const words<N> ua = na ? negate(a) : a, ub = nb ? negate(b) : b;
  udivmod(ua, ub, q, r);
  if (na != nb) q = negate(q);
  if (na) r = negate(r);
}

// The width and signedness of the C++ integer types, as operands of ap_[u]int arithmetic.
template <class T>
struct native {
  enum { known = 0, width = 0, is_signed = 0 };
};
#define MCPL_AP_NATIVE(T, W, S) \
  template <>                   \
  struct native<T> {            \
    enum { known = 1, width = W, is_signed = S };        \
  }
MCPL_AP_NATIVE(bool, 1, 0);
MCPL_AP_NATIVE(char, 8, (char(-1) < char(0)));
MCPL_AP_NATIVE(signed char, 8, 1);
MCPL_AP_NATIVE(unsigned char, 8, 0);
MCPL_AP_NATIVE(short, 16, 1);
MCPL_AP_NATIVE(unsigned short, 16, 0);
MCPL_AP_NATIVE(int, 32, 1);
MCPL_AP_NATIVE(unsigned int, 32, 0);
MCPL_AP_NATIVE(long, 8 * sizeof(long), 1);
MCPL_AP_NATIVE(unsigned long, 8 * sizeof(long), 0);
MCPL_AP_NATIVE(long long, 64, 1);
MCPL_AP_NATIVE(unsigned long long, 64, 0);
#undef MCPL_AP_NATIVE

template <bool B, class T = void>
struct enable_if {};
template <class T>
struct enable_if<true, T> {
  typedef T type;
};

// A native integer as words (sign-extended for signed types).
template <int N, class T>
inline words<N> words_of(T v) {
  const bool neg = native<T>::is_signed && v < T(0);
  words<N> r;
  r.w[0] = native<T>::is_signed ? uint64_t(int64_t(v)) : uint64_t(v);
  for (int i = 1; i < N; ++i) r.w[i] = neg ? ~uint64_t(0) : 0;
  return r;
}

// Whether to round a truncated magnitude up by one for the quantisation mode Q, from the
// first dropped bit (half), whether any bit below it is set (sticky), the sign, and the
// truncated magnitude's lowest bit.
template <ap_q_mode Q>
MCPL_AP_INLINE bool round_decision(bool half, bool sticky, bool negative, bool truncated_odd) {
  switch (Q) {
    case AP_TRN: return negative && (half || sticky);  // toward minus infinity: magnitude grows
    case AP_TRN_ZERO: return false;
    case AP_RND: return half && (sticky || !negative);
    case AP_RND_ZERO: return half && sticky;
    case AP_RND_MIN_INF: return half && (sticky || negative);
    case AP_RND_INF: return half;
    case AP_RND_CONV: return half && (sticky || truncated_odd);
  }
  return false;
}

// Rounding of an unsigned magnitude shifted right by k bits, sign given apart: returns the
// increment (0 or 1) to add to the truncated magnitude for the quantisation mode Q.
template <ap_q_mode Q, int N>
MCPL_AP_INLINE bool round_up(const words<N>& mag, int k, bool negative, bool truncated_odd) {
  if (k <= 0) return false;
  return round_decision<Q>(test_bit(mag, k - 1), any_below(mag, k - 1), negative, truncated_odd);
}

#if MCPL_AP_INT128
// quantize's common case on two words (products and sums of values up to 64 bits, the bulk of
// a kernel's arithmetic) with the default overflow mode: the same steps on a native 128-bit
// magnitude.
template <int W, bool S, ap_q_mode Q, int NM>
MCPL_AP_INLINE words<nwords<W>::value> quantize_wrap128(bool negative, const words<NM>& mag, int k) {
  enum { NR = nwords<W>::value };
  u128 m = NM == 1 ? u128(mag.w[0]) : (u128(mag.w[NM - 1]) << 64) | mag.w[0];
  if (m != 0 && k < 0) {
    m = -k >= 128 ? u128(0) : m << -k;
  } else if (m != 0 && k > 0) {
    const u128 t = k >= 128 ? u128(0) : m >> k;
    const bool half = k - 1 < 128 && ((m >> (k - 1)) & 1) != 0;
    const bool sticky = k - 1 >= 128 ? m != 0 : (k - 1 > 0 && (m & ((u128(1) << (k - 1)) - 1)) != 0);
    m = t + (round_decision<Q>(half, sticky, negative, (t & 1) != 0) ? 1 : 0);
  }
  if (m == 0) negative = false;
  const u128 v = negative ? -m : m;
  words<NR> r;
  r.w[0] = uint64_t(v);
  if (NR > 1) r.w[NR - 1] = uint64_t(v >> 64);
  normalize<W, S>(r);
  return r;
}
#endif

// The W-bit result (signedness S) of a value given as sign and unsigned magnitude `mag`,
// scaled by 2^-k (k > 0: k bits are dropped with quantisation Q; k < 0: shifted left), with
// the overflow mode O and N_SAT saturation bits. The whole conversion of ap_[u]fixed.
template <int W, bool S, ap_q_mode Q, ap_o_mode O, int N_SAT, int NM>
MCPL_AP_INLINE words<nwords<W>::value> quantize(bool negative, const words<NM>& mag, int k) {
  enum { NR = nwords<W>::value, ND0 = nwords<W + 3>::value, ND = ND0 > NM ? ND0 : NM };
#if MCPL_AP_INT128
  if (ND <= 2 && O == AP_WRAP && N_SAT == 0) return quantize_wrap128<W, S, Q>(negative, mag, k);
#endif
  const int len = bit_length(mag);
  words<ND> m = resize<ND>(mag, false);
  bool big = false;  // the magnitude needs more than W + 1 bits: certainly out of range
  if (len == 0) {
    negative = false;
  } else if (k < 0) {
    big = len - k > W + 1;
    m = shl(m, -k);
  } else if (k > 0) {
    const words<ND> t = shr(m, k, false);
    const bool inc = round_up<Q>(m, k, negative, test_bit(t, 0));
    m = inc ? add(t, from_u64<ND>(1)) : t;
    big = len - k > W + 1;
    if (is_zero(m)) negative = false;
  } else {
    big = len > W + 1;
  }
  // The exact value modulo 2^(64 ND); when not big it is the value itself.
  const words<ND> v = negative ? negate(m) : m;
  if (O == AP_WRAP && N_SAT == 0) {  // the default: the low W bits, whatever the range (the path below gives the same)
    words<NR> r = resize<NR>(v, false);
    normalize<W, S>(r);
    return r;
  }
  // Range of the target.
  words<ND> maxv = zero_words<ND>(), minv = zero_words<ND>();
  maxv = sub(shl(from_u64<ND>(1), S ? W - 1 : W), from_u64<ND>(1));
  if (S) minv = negate(shl(from_u64<ND>(1), W - 1));
  const bool over = !negative ? (big || less(maxv, v, true)) : false;
  const bool under = negative ? (big || (S ? less(v, minv, true) : true)) : false;
  words<ND> out = v;
  if (over || under) {
    switch (O) {
      case AP_SAT:
        out = over ? maxv : minv;
        break;
      case AP_SAT_ZERO:
        out = zero_words<ND>();
        break;
      case AP_SAT_SYM:
        out = over ? maxv : (S ? negate(maxv) : minv);
        break;
      case AP_WRAP:
        if (N_SAT > 0) {
          // The N_SAT top bits saturate (signed: the sign, then its inverse), the rest wraps.
          const int n = N_SAT > W ? W : N_SAT;
          for (int i = W - n; i < W; ++i) {
            const bool bit = S ? (i == W - 1 ? negative : !negative) : !negative;
            assign_bit(out, i, bit);
          }
        }
        break;
      case AP_WRAP_SM:
        if (S) {
          // Sign-magnitude wrap, as SystemC's SC_WRAP_SM: with no saturated bits the sign is
          // the lowest deleted bit (bit W); with N_SAT, the top N_SAT bits saturate as for
          // AP_WRAP. Either way the bits below are inverted when the bit just above them
          // differs from the sign or saturated bit that now stands there, so the magnitude
          // folds back instead of jumping.
          const int n = N_SAT > W ? W : N_SAT;
          const int low = n == 0 ? W - 1 : W - n;  // the kept bits are 0 .. low - 1
          const bool top = n == 0 ? test_bit(v, W) : (low == W - 1 ? negative : !negative);
          if (test_bit(v, low) != top)
            for (int i = 0; i < low; ++i) assign_bit(out, i, !test_bit(v, i));
          for (int i = low; i < W; ++i) {
            const bool bit = n == 0 ? top : (i == W - 1 ? negative : !negative);
            assign_bit(out, i, bit);
          }
        }
        break;
    }
  }
  if (O == AP_SAT_SYM && S && !over && !under && equal(v, minv)) out = negate(maxv);
  words<NR> r = resize<NR>(out, false);
  normalize<W, S>(r);
  return r;
}

}  // namespace ap_detail

#endif  // MCPL_AP_COMMON_H
