// ap_fixed<W, I, Q, O, N> and ap_ufixed<W, I, Q, O, N>: fixed-point numbers with the Vitis
// HLS API. A value is V * 2^-(W - I) with V a W-bit two's-complement (or unsigned) integer;
// I may exceed W or be negative. Arithmetic is exact in a widened result type (Vitis's
// RType: + and - grow by one integer bit, * adds the widths, / keeps the dividend's fraction);
// quantisation Q and overflow O are applied only on construction and assignment.
//
// Floating point does not mix implicitly: write ap_fixed<..>(0.5), and to_double() or an
// explicit cast back. Code that compiles here therefore compiles with Vitis's own headers
// too, and a kernel cannot silently compute in double.
#ifndef MCPL_AP_FIXED_H
#define MCPL_AP_FIXED_H

#include "ap_int.h"

#include <math.h>
#include <stdlib.h>

#include <iostream>
#include <string>

namespace ap_detail {

// Result types of a binary operation on two fixed-point types (F = W - I).
template <int W1, int I1, bool S1, int W2, int I2, bool S2>
struct fixed_rtype {
  enum {
    F1 = W1 - I1,
    F2 = W2 - I2,
    F = AP_MAX(F1, F2),
    ext_i = AP_MAX(I1 + (S2 && !S1), I2 + (S1 && !S2)),
    mult_w = W1 + W2,
    mult_i = I1 + I2,
    plus_i = ext_i + 1,
    plus_w = plus_i + F,
    div_w = W1 + AP_MAX(W2 - I2, 0) + S2,
    div_i = I1 + (W2 - I2) + S2,
    logic_i = ext_i,
    logic_w = ext_i + F,
    sign = S1 || S2
  };
  typedef ap_fixed_base<mult_w, mult_i, sign, AP_TRN, AP_WRAP, 0> mult;
  typedef ap_fixed_base<plus_w, plus_i, sign, AP_TRN, AP_WRAP, 0> plus;
  typedef ap_fixed_base<plus_w, plus_i, true, AP_TRN, AP_WRAP, 0> minus;
  typedef ap_fixed_base<div_w, div_i, sign, AP_TRN, AP_WRAP, 0> div;
  typedef ap_fixed_base<logic_w, logic_i, sign, AP_TRN, AP_WRAP, 0> logic;
};

// A source value V * 2^-FS (WS bits, signedness SS) in a type with FR fraction bits that
// holds it exactly: sign-extended and shifted left, WR bits, signedness SR.
template <int WR, bool SR, int FR, int WS, bool SS, int FS>
MCPL_AP_INLINE words<nwords<WR>::value> align(const words<nwords<WS>::value>& v) {
  static_assert(FR >= FS, "align: the result must keep every fraction bit");
  words<nwords<WR>::value> r = resize<nwords<WR>::value>(v, SS && top_bit(v));
  r = shl(r, FR - FS);
  normalize<WR, SR>(r);
  return r;
}

}  // namespace ap_detail

template <int W, int I, bool S = true, ap_q_mode Q = AP_TRN, ap_o_mode O = AP_WRAP, int N = 0>
struct ap_fixed_base {
  static_assert(W >= 1, "ap_[u]fixed: the width must be at least 1");
  static_assert(N >= 0, "ap_[u]fixed: the number of saturation bits must not be negative");
  enum { width = W, iwidth = I, fwidth = W - I, NW = ap_detail::nwords<W>::value };
  static const bool sign_flag = S;
  static const ap_q_mode qmode = Q;
  static const ap_o_mode omode = O;
  typedef ap_detail::words<NW> rep_t;
  rep_t V;

  // Copies are the implicit ones: the type stays trivially copyable (a stream token).
  ap_fixed_base() : V(ap_detail::zero_words<NW>()) {}
  template <int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2>
  ap_fixed_base(const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& o) {
    set_from<W2, S2, W2 - I2>(o.V);
  }
  template <int W2, bool S2>
  ap_fixed_base(const ap_int_base<W2, S2>& o) {
    set_from<W2, S2, 0>(o.V);
  }
#define MCPL_AP_FIXED_FROM(T)                                                                  \
  ap_fixed_base(T v) {                                                                         \
    set_from<ap_detail::native<T>::width, ap_detail::native<T>::is_signed, 0>(                 \
        ap_detail::words_of<ap_detail::nwords<ap_detail::native<T>::width>::value>(v));        \
  }
  MCPL_AP_FIXED_FROM(bool)
  MCPL_AP_FIXED_FROM(char)
  MCPL_AP_FIXED_FROM(signed char)
  MCPL_AP_FIXED_FROM(unsigned char)
  MCPL_AP_FIXED_FROM(short)
  MCPL_AP_FIXED_FROM(unsigned short)
  MCPL_AP_FIXED_FROM(int)
  MCPL_AP_FIXED_FROM(unsigned int)
  MCPL_AP_FIXED_FROM(long)
  MCPL_AP_FIXED_FROM(unsigned long)
  MCPL_AP_FIXED_FROM(long long)
  MCPL_AP_FIXED_FROM(unsigned long long)
#undef MCPL_AP_FIXED_FROM
  // Exact: the double's bits are quantised and checked for overflow like any other source.
  // NaN gives zero; an infinity overflows (and saturates or wraps as O says).
  ap_fixed_base(double d) { set_from_double(d); }
  ap_fixed_base(float f) { set_from_double(double(f)); }
  // A decimal constant ("-1.25", "3.14159265358979323846"), rounded once, exactly, with Q;
  // or an integer with a 0x / 0b / 0o prefix.
  explicit ap_fixed_base(const char* s) { set_from_string(s); }

  // Conversion out. to_int() and friends truncate toward zero, as a C cast of a double does.
  double to_double() const {
    const bool neg = is_neg();
    const rep_t m = neg ? ap_detail::negate(V) : V;
    double d = 0;
    for (int i = NW - 1; i >= 0; --i) d = d * 18446744073709551616.0 + double(m.w[i]);
    d = ldexp(d, -(W - I));
    return neg ? -d : d;
  }
  float to_float() const { return float(to_double()); }
  explicit operator double() const { return to_double(); }
  explicit operator float() const { return to_float(); }
  ap_int_base<AP_MAX(I, 1), S> to_ap_int_base() const {
    enum { NX = ap_detail::nwords<W + 1>::value };
    const bool neg = is_neg();
    ap_detail::words<NX> m = ap_detail::resize<NX>(V, neg);
    if (neg) m = ap_detail::negate(m);
    m = W - I > 0 ? ap_detail::shr(m, W - I, false) : ap_detail::shl(m, I - W);
    if (neg) m = ap_detail::negate(m);
    ap_int_base<AP_MAX(I, 1), S> r;
    r.V = ap_detail::resize<ap_detail::nwords<AP_MAX(I, 1)>::value>(m, neg);
    ap_detail::normalize<AP_MAX(I, 1), S>(r.V);
    return r;
  }
  int to_int() const { return to_ap_int_base().to_int(); }
  unsigned to_uint() const { return to_ap_int_base().to_uint(); }
  long to_long() const { return to_ap_int_base().to_long(); }
  unsigned long to_ulong() const { return to_ap_int_base().to_ulong(); }
  long long to_int64() const { return to_ap_int_base().to_int64(); }
  unsigned long long to_uint64() const { return to_ap_int_base().to_uint64(); }
  bool to_bool() const { return !ap_detail::is_zero(V); }
  int length() const { return W; }
  bool is_neg() const { return S && ap_detail::top_bit(V); }

  // Bits of V (bit 0 is the LSB, 2^-(W-I)).
  bool operator[](int i) const { return ap_detail::test_bit(V, i); }
  bool get_bit(int i) const { return ap_detail::test_bit(V, i); }
  void set_bit(int i, bool v) {
    ap_detail::assign_bit(V, i, v);
    ap_detail::normalize<W, S>(V);
  }
  ap_int_base<W, false> range(int hi, int lo) const {
    ap_int_base<W, false> r;
    for (int i = lo; i <= hi && i < W; ++i) ap_detail::assign_bit(r.V, i - lo, get_bit(i));
    return r;
  }
  ap_int_base<W, false> range() const { return range(W - 1, 0); }
  template <int W2, bool S2>
  void set_range(int hi, int lo, const ap_int_base<W2, S2>& v) {
    for (int i = lo; i <= hi && i < W; ++i) ap_detail::assign_bit(V, i, v.test(i - lo));
    ap_detail::normalize<W, S>(V);
  }

  // Assignment operators: the exact result is quantised back into this type.
  template <class T>
  ap_fixed_base& operator+=(const T& o) { return *this = ap_fixed_base(*this + o); }
  template <class T>
  ap_fixed_base& operator-=(const T& o) { return *this = ap_fixed_base(*this - o); }
  template <class T>
  ap_fixed_base& operator*=(const T& o) { return *this = ap_fixed_base(*this * o); }
  template <class T>
  ap_fixed_base& operator/=(const T& o) { return *this = ap_fixed_base(*this / o); }
  ap_fixed_base& operator++() { return *this += 1; }
  ap_fixed_base& operator--() { return *this -= 1; }
  ap_fixed_base operator++(int) {
    const ap_fixed_base t = *this;
    ++*this;
    return t;
  }
  ap_fixed_base operator--(int) {
    const ap_fixed_base t = *this;
    --*this;
    return t;
  }

  // Shifts move V within the same type (bits shifted out are lost, no quantisation or
  // overflow handling); a negative count shifts the other way.
  ap_fixed_base operator<<(int k) const {
    if (k < 0) return *this >> -k;
    ap_fixed_base r;
    r.V = ap_detail::shl(V, k);
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  ap_fixed_base operator>>(int k) const {
    if (k < 0) return *this << -k;
    ap_fixed_base r;
    r.V = ap_detail::shr(V, k, is_neg());
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  template <int W2>
  ap_fixed_base operator<<(const ap_int_base<W2, false>& k) const { return *this << int(k.V.w[0]); }
  template <int W2>
  ap_fixed_base operator>>(const ap_int_base<W2, false>& k) const { return *this >> int(k.V.w[0]); }
  ap_fixed_base& operator<<=(int k) { return *this = *this << k; }
  ap_fixed_base& operator>>=(int k) { return *this = *this >> k; }

  ap_fixed_base<W + 1, I + 1, true, AP_TRN, AP_WRAP, 0> operator-() const {
    ap_fixed_base<W + 1, I + 1, true, AP_TRN, AP_WRAP, 0> r;
    r.V = ap_detail::negate(ap_detail::align<W + 1, true, W - I, W, S, W - I>(V));
    ap_detail::normalize<W + 1, true>(r.V);
    return r;
  }
  ap_fixed_base operator+() const { return *this; }
  ap_fixed_base operator~() const {
    ap_fixed_base r;
    r.V = ap_detail::bit_not(V);
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  bool operator!() const { return ap_detail::is_zero(V); }

  // Decimal (exact: every fraction bit is a finite decimal digit), or V's bits in radix 2,
  // 8 or 16 with the binary point marked.
  std::string to_string(int radix = 10) const;

  // The whole conversion: a source V2 * 2^-F2 of W2 bits, quantised and overflow-handled.
  template <int W2, bool S2, int F2>
  MCPL_AP_INLINE void set_from(const ap_detail::words<ap_detail::nwords<W2>::value>& v) {
    enum { NM = ap_detail::nwords<W2 + 1>::value };
    const bool neg = S2 && ap_detail::top_bit(v);
    ap_detail::words<NM> mag = ap_detail::resize<NM>(v, neg);
    if (neg) mag = ap_detail::negate(mag);
    V = ap_detail::quantize<W, S, Q, O, N>(neg, mag, F2 - (W - I));
  }

 private:
  void set_from_double(double d) {
    if (!(d == d)) {
      V = ap_detail::zero_words<NW>();
      return;
    }
    const bool neg = d < 0;
    const double m = neg ? -d : d;
    if (m - m != 0) {  // infinity: a magnitude far beyond any width
      ap_detail::words<NW + 1> huge = ap_detail::zero_words<NW + 1>();
      huge.w[NW] = 1;
      V = ap_detail::quantize<W, S, Q, O, N>(neg, huge, -2);
      return;
    }
    int e = 0;
    const double f = frexp(m, &e);  // m = f * 2^e, 0.5 <= f < 1
    const uint64_t mant = uint64_t(ldexp(f, 53));
    // m = mant * 2^(e - 53): dropping (53 - e) - F bits of V's scale.
    V = ap_detail::quantize<W, S, Q, O, N>(neg, ap_detail::from_u64<1>(mant), (53 - e) - (W - I));
  }
  void set_from_string(const char* s);
};

template <int W, int I, ap_q_mode Q = AP_TRN, ap_o_mode O = AP_WRAP, int N = 0>
struct ap_fixed : ap_fixed_base<W, I, true, Q, O, N> {
  typedef ap_fixed_base<W, I, true, Q, O, N> Base;
  ap_fixed() {}
  template <class T>
  ap_fixed(const T& v) : Base(v) {}
  ap_fixed(const char* s) : Base(s) {}
};

template <int W, int I, ap_q_mode Q = AP_TRN, ap_o_mode O = AP_WRAP, int N = 0>
struct ap_ufixed : ap_fixed_base<W, I, false, Q, O, N> {
  typedef ap_fixed_base<W, I, false, Q, O, N> Base;
  ap_ufixed() {}
  template <class T>
  ap_ufixed(const T& v) : Base(v) {}
  ap_ufixed(const char* s) : Base(s) {}
};

// ap_int from ap_fixed: the integer part, truncated toward zero; low bits kept.
template <int W, bool S>
template <int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2>
ap_int_base<W, S>::ap_int_base(const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& f) {
  *this = ap_int_base<W, S>(f.to_ap_int_base());
}

// ---- strings

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
void ap_fixed_base<W, I, S, Q, O, N>::set_from_string(const char* s) {
  while (*s == ' ') ++s;
  bool neg = false;
  if (*s == '-' || *s == '+') neg = *s++ == '-';
  if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X' || s[1] == 'b' || s[1] == 'B' || s[1] == 'o' || s[1] == 'O')) {
    ap_int_base<AP_MAX(W, 64) + 2, true> v(s);
    if (neg) v = ap_int_base<AP_MAX(W, 64) + 2, true>(-v);
    *this = ap_fixed_base(v);
    return;
  }
  // Decimal: M / 10^k with up to 150 significant digits (500 bits).
  enum { NB = 8 + (W - I > 0 ? (W - I + 63) / 64 : 0) };
  ap_detail::words<NB> m = ap_detail::zero_words<NB>(), p10 = ap_detail::from_u64<NB>(1);
  const ap_detail::words<NB> ten = ap_detail::from_u64<NB>(10);
  int digits = 0, exp10 = 0;
  bool point = false;
  for (; *s; ++s) {
    if (*s == '.' && !point) {
      point = true;
      continue;
    }
    if (*s == 'e' || *s == 'E') {
      exp10 = atoi(s + 1);
      break;
    }
    if (*s < '0' || *s > '9') break;
    if (digits < 150) {
      m = ap_detail::add(ap_detail::mul(m, ten), ap_detail::from_u64<NB>(uint64_t(*s - '0')));
      if (point) p10 = ap_detail::mul(p10, ten);
      ++digits;
    } else if (!point) {
      ++exp10;  // digits beyond the 150th are dropped; keep the magnitude
    }
  }
  for (; exp10 > 0; --exp10) m = ap_detail::mul(m, ten);
  for (; exp10 < 0; ++exp10) p10 = ap_detail::mul(p10, ten);
  // value = m / p10; V = value * 2^F. q = floor(m * 2^t / p10) with t >= F + 3, and a sticky
  // bit for the remainder, so that the one rounding below sees the half and the rest.
  const int F = W - I;
  const int t = F + 3 > 0 ? F + 3 : 0;
  ap_detail::words<NB> q, r;
  ap_detail::udivmod(ap_detail::shl(m, t), p10, q, r);
  q = ap_detail::shl(q, 1);
  q.w[0] |= ap_detail::is_zero(r) ? 0 : 1;
  V = ap_detail::quantize<W, S, Q, O, N>(neg, q, t + 1 - F);
}

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
std::string ap_fixed_base<W, I, S, Q, O, N>::to_string(int radix) const {
  const int F = W - I;
  if (radix != 10) {
    const ap_int_base<W, false> bits = range();
    std::string b = bits.to_string(radix, false);
    return b + (F != 0 ? " (2^-" + std::to_string(F) + ")" : "");
  }
  enum { NX = ap_detail::nwords<W + 5 + (I > W ? I - W : 0)>::value };
  const bool neg = is_neg();
  ap_detail::words<NX> m = ap_detail::resize<NX>(V, neg);
  if (neg) m = ap_detail::negate(m);
  if (F < 0) m = ap_detail::shl(m, -F);
  const int fb = F > 0 ? F : 0;
  ap_detail::words<NX> ip = ap_detail::shr(m, fb, false);
  ap_detail::words<NX> fp = ap_detail::sub(m, ap_detail::shl(ip, fb));
  ap_int_base<64 * NX, false> integer;
  integer.V = ip;
  std::string out = neg ? "-" : "";
  out += integer.to_string(10, false);
  if (!ap_detail::is_zero(fp)) {
    out += '.';
    const ap_detail::words<NX> ten = ap_detail::from_u64<NX>(10);
    while (!ap_detail::is_zero(fp)) {
      fp = ap_detail::mul(fp, ten);
      const ap_detail::words<NX> d = ap_detail::shr(fp, fb, false);
      out += char('0' + d.w[0]);
      fp = ap_detail::sub(fp, ap_detail::shl(d, fb));
    }
  }
  return out;
}

template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
inline std::ostream& operator<<(std::ostream& os, const ap_fixed_base<W, I, S, Q, O, N>& v) {
  return os << v.to_string(10);
}

// ---- binary operators

namespace ap_detail {
// Native integers and ap_int as fixed-point operands with no fraction bits.
template <class T>
struct as_fixed {
  typedef ap_fixed_base<native<T>::width, native<T>::width, native<T>::is_signed, AP_TRN, AP_WRAP, 0> type;
};
}  // namespace ap_detail

#define MCPL_AP_FIXED_ARITH(OP, KIND, ...)                                                      \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, int W2, int I2, bool S2, \
            ap_q_mode Q2, ap_o_mode O2, int N2>                                                 \
  MCPL_AP_INLINE typename ap_detail::fixed_rtype<W1, I1, S1, W2, I2, S2>::KIND operator OP(     \
      const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a, const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) { \
    typedef ap_detail::fixed_rtype<W1, I1, S1, W2, I2, S2> RT;                                  \
    typedef typename RT::KIND R;                                                                \
    R r;                                                                                        \
    __VA_ARGS__;                                                                                     \
    ap_detail::normalize<R::width, R::sign_flag>(r.V);                                          \
    return r;                                                                                   \
  }                                                                                             \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, int W2, bool S2>       \
  inline typename ap_detail::fixed_rtype<W1, I1, S1, W2, W2, S2>::KIND operator OP(             \
      const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a, const ap_int_base<W2, S2>& b) {           \
    return a OP ap_fixed_base<W2, W2, S2, AP_TRN, AP_WRAP, 0>(b);                               \
  }                                                                                             \
  template <int W1, bool S1, int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2>       \
  inline typename ap_detail::fixed_rtype<W1, W1, S1, W2, I2, S2>::KIND operator OP(             \
      const ap_int_base<W1, S1>& a, const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) {           \
    return ap_fixed_base<W1, W1, S1, AP_TRN, AP_WRAP, 0>(a) OP b;                               \
  }                                                                                             \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, class T>               \
  inline typename ap_detail::enable_if<                                                         \
      ap_detail::native<T>::known,                                                              \
      typename ap_detail::fixed_rtype<W1, I1, S1, ap_detail::native<T>::width,                  \
                                      ap_detail::native<T>::width,                              \
                                      ap_detail::native<T>::is_signed>::KIND>::type             \
  operator OP(const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a, T b) {                            \
    return a OP typename ap_detail::as_fixed<T>::type(b);                                       \
  }                                                                                             \
  template <int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2, class T>               \
  inline typename ap_detail::enable_if<                                                         \
      ap_detail::native<T>::known,                                                              \
      typename ap_detail::fixed_rtype<ap_detail::native<T>::width, ap_detail::native<T>::width, \
                                      ap_detail::native<T>::is_signed, W2, I2, S2>::KIND>::type \
  operator OP(T a, const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) {                            \
    return typename ap_detail::as_fixed<T>::type(a) OP b;                                       \
  }

#define MCPL_AP_ALIGN(X, WX, IX, SX) \
  (ap_detail::align<R::width, R::sign_flag, R::fwidth, WX, SX, WX - IX>(X.V))
MCPL_AP_FIXED_ARITH(+, plus, r.V = ap_detail::add(MCPL_AP_ALIGN(a, W1, I1, S1), MCPL_AP_ALIGN(b, W2, I2, S2)))
MCPL_AP_FIXED_ARITH(-, minus, r.V = ap_detail::sub(MCPL_AP_ALIGN(a, W1, I1, S1), MCPL_AP_ALIGN(b, W2, I2, S2)))
MCPL_AP_FIXED_ARITH(&, logic, {
  const typename R::rep_t x = MCPL_AP_ALIGN(a, W1, I1, S1), y = MCPL_AP_ALIGN(b, W2, I2, S2);
  for (int i = 0; i < R::NW; ++i) r.V.w[i] = x.w[i] & y.w[i];
})
MCPL_AP_FIXED_ARITH(|, logic, {
  const typename R::rep_t x = MCPL_AP_ALIGN(a, W1, I1, S1), y = MCPL_AP_ALIGN(b, W2, I2, S2);
  for (int i = 0; i < R::NW; ++i) r.V.w[i] = x.w[i] | y.w[i];
})
MCPL_AP_FIXED_ARITH(^, logic, {
  const typename R::rep_t x = MCPL_AP_ALIGN(a, W1, I1, S1), y = MCPL_AP_ALIGN(b, W2, I2, S2);
  for (int i = 0; i < R::NW; ++i) r.V.w[i] = x.w[i] ^ y.w[i];
})
// The product of the two integers has exactly F1 + F2 fraction bits: no alignment.
MCPL_AP_FIXED_ARITH(*, mult, {
  const typename R::rep_t x = ap_detail::align<R::width, R::sign_flag, 0, W1, S1, 0>(a.V);
  const typename R::rep_t y = ap_detail::align<R::width, R::sign_flag, 0, W2, S2, 0>(b.V);
  r.V = ap_detail::mul(x, y);
})
// V = (V1 << max(F2, 0)) / V2, truncated toward zero (the result keeps F1 fraction bits, or
// F1 - F2 when F2 < 0), computed at a width that holds the shifted dividend.
MCPL_AP_FIXED_ARITH(/, div, {
  enum { F2 = W2 - I2, SH = F2 > 0 ? F2 : 0, WD = AP_MAX(W1 + SH, W2) + 2 };
  const ap_detail::words<ap_detail::nwords<WD>::value> x = ap_detail::align<WD, true, SH, W1, S1, 0>(a.V);
  const ap_detail::words<ap_detail::nwords<WD>::value> y = ap_detail::align<WD, true, 0, W2, S2, 0>(b.V);
  ap_detail::words<ap_detail::nwords<WD>::value> q, rem;
  ap_detail::divmod(x, y, true, q, rem);
  r.V = ap_detail::resize<R::NW>(q, ap_detail::top_bit(q));
})
#undef MCPL_AP_ALIGN
#undef MCPL_AP_FIXED_ARITH

// Comparisons are exact: both sides are aligned to a signed type that holds either.
template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, int W2, int I2, bool S2,
          ap_q_mode Q2, ap_o_mode O2, int N2>
MCPL_AP_INLINE int ap_fixed_compare(const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a,
                            const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) {
  typedef typename ap_detail::fixed_rtype<W1, I1, S1, W2, I2, S2>::minus R;
  const typename R::rep_t x = ap_detail::align<R::width, true, R::fwidth, W1, S1, W1 - I1>(a.V);
  const typename R::rep_t y = ap_detail::align<R::width, true, R::fwidth, W2, S2, W2 - I2>(b.V);
  if (ap_detail::equal(x, y)) return 0;
  return ap_detail::less(x, y, true) ? -1 : 1;
}
#define MCPL_AP_FIXED_COMPARE(OP)                                                                 \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, int W2, int I2, bool S2, \
            ap_q_mode Q2, ap_o_mode O2, int N2>                                                   \
  inline bool operator OP(const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a,                         \
                          const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) {                       \
    return ap_fixed_compare(a, b) OP 0;                                                           \
  }                                                                                               \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, int W2, bool S2>         \
  inline bool operator OP(const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a, const ap_int_base<W2, S2>& b) { \
    return ap_fixed_compare(a, ap_fixed_base<W2, W2, S2, AP_TRN, AP_WRAP, 0>(b)) OP 0;            \
  }                                                                                               \
  template <int W1, bool S1, int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2>         \
  inline bool operator OP(const ap_int_base<W1, S1>& a, const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) { \
    return ap_fixed_compare(ap_fixed_base<W1, W1, S1, AP_TRN, AP_WRAP, 0>(a), b) OP 0;            \
  }                                                                                               \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1, class T>                 \
  inline typename ap_detail::enable_if<ap_detail::native<T>::known, bool>::type operator OP(      \
      const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a, T b) {                                      \
    return ap_fixed_compare(a, typename ap_detail::as_fixed<T>::type(b)) OP 0;                    \
  }                                                                                               \
  template <int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2, class T>                 \
  inline typename ap_detail::enable_if<ap_detail::native<T>::known, bool>::type operator OP(      \
      T a, const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& b) {                                      \
    return ap_fixed_compare(typename ap_detail::as_fixed<T>::type(a), b) OP 0;                    \
  }                                                                                               \
  template <int W1, int I1, bool S1, ap_q_mode Q1, ap_o_mode O1, int N1>                          \
  inline bool operator OP(const ap_fixed_base<W1, I1, S1, Q1, O1, N1>& a, double b) {             \
    return a.to_double() OP b;                                                                    \
  }
MCPL_AP_FIXED_COMPARE(==)
MCPL_AP_FIXED_COMPARE(!=)
MCPL_AP_FIXED_COMPARE(<)
MCPL_AP_FIXED_COMPARE(<=)
MCPL_AP_FIXED_COMPARE(>)
MCPL_AP_FIXED_COMPARE(>=)
#undef MCPL_AP_FIXED_COMPARE

#endif  // MCPL_AP_FIXED_H
