// ap_int<W> and ap_uint<W>: arbitrary-precision integers with the Vitis HLS API and widening
// rules (see ap_common.h for the representation). Results of + - * / % & | ^ are as wide as
// the exact result needs (Vitis's RType); assignment to a narrower type keeps the low bits.
#ifndef MCPL_AP_INT_H
#define MCPL_AP_INT_H

#include "ap_common.h"

#include <math.h>

#include <iostream>
#include <string>

template <int W, bool S>
struct ap_int_base;
template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
struct ap_fixed_base;

namespace ap_detail {

// Result types of a binary operation on ap_int_base<W1, S1> and ap_int_base<W2, S2>.
template <int W1, bool S1, int W2, bool S2>
struct int_rtype {
  enum {
    ext = AP_MAX(W1 + (S2 && !S1), W2 + (S1 && !S2)),
    mult_w = W1 + W2,
    plus_w = ext + 1,
    div_w = W1 + S2,
    mod_w = AP_MIN(W1, W2 + (!S2 && S1)),
    logic_w = ext,
    sign = S1 || S2
  };
  typedef ap_int_base<mult_w, sign> mult;
  typedef ap_int_base<plus_w, sign> plus;
  typedef ap_int_base<plus_w, true> minus;
  typedef ap_int_base<div_w, sign> div;
  typedef ap_int_base<mod_w, S1> mod;
  typedef ap_int_base<logic_w, sign> logic;
};

// The smallest native type for the implicit conversion (Vitis's RetType).
template <int W, bool S>
struct ret_type {
  typedef long long type;
};
template <int W>
struct ret_type<W, false> {
  typedef unsigned long long type;
};

inline int digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'z') return c - 'a' + 10;
  if (c >= 'A' && c <= 'Z') return c - 'A' + 10;
  return 99;
}

}  // namespace ap_detail

template <int W, bool S>
struct ap_int_base {
  static_assert(W >= 1, "ap_[u]int: the width must be at least 1");
  enum { width = W, NW = ap_detail::nwords<W>::value };
  static const bool sign_flag = S;
  typedef ap_detail::words<NW> rep_t;
  rep_t V;

  // Construction: from nothing (zero), native integers, floating point (truncated toward
  // zero, as a C cast), other widths (low bits kept), ap_fixed (integer part, toward zero)
  // and strings ("0x..", "0b..", "0o..", decimal, or digits in a given radix).
  ap_int_base() : V(ap_detail::zero_words<NW>()) {}
  template <int W2, bool S2>
  ap_int_base(const ap_int_base<W2, S2>& o) {
    V = ap_detail::resize<NW>(o.V, S2 && ap_detail::top_bit(o.V));
    ap_detail::normalize<W, S>(V);
  }
  template <int W2, int I2, bool S2, ap_q_mode Q2, ap_o_mode O2, int N2>
  ap_int_base(const ap_fixed_base<W2, I2, S2, Q2, O2, N2>& f);
#define MCPL_AP_INT_FROM(T)                      \
  ap_int_base(T v) : V(ap_detail::words_of<NW>(v)) { \
    ap_detail::normalize<W, S>(V);               \
  }
  MCPL_AP_INT_FROM(bool)
  MCPL_AP_INT_FROM(char)
  MCPL_AP_INT_FROM(signed char)
  MCPL_AP_INT_FROM(unsigned char)
  MCPL_AP_INT_FROM(short)
  MCPL_AP_INT_FROM(unsigned short)
  MCPL_AP_INT_FROM(int)
  MCPL_AP_INT_FROM(unsigned int)
  MCPL_AP_INT_FROM(long)
  MCPL_AP_INT_FROM(unsigned long)
  MCPL_AP_INT_FROM(long long)
  MCPL_AP_INT_FROM(unsigned long long)
#undef MCPL_AP_INT_FROM
  ap_int_base(double d);
  ap_int_base(float f) : ap_int_base(double(f)) {}
  explicit ap_int_base(const char* s) { from_string(s, 0); }
  ap_int_base(const char* s, signed char radix) { from_string(s, radix); }

  // Conversion.
  bool is_neg() const { return S && ap_detail::top_bit(V); }
  int to_int() const { return int(V.w[0]); }
  unsigned to_uint() const { return unsigned(V.w[0]); }
  long to_long() const { return long(V.w[0]); }
  unsigned long to_ulong() const { return static_cast<unsigned long>(V.w[0]); }
  long long to_int64() const { return static_cast<long long>(V.w[0]); }
  unsigned long long to_uint64() const { return V.w[0]; }
  bool to_bool() const { return !ap_detail::is_zero(V); }
  double to_double() const {
    const bool neg = is_neg();
    const rep_t m = neg ? ap_detail::negate(V) : V;
    double d = 0;
    for (int i = NW - 1; i >= 0; --i) d = d * 18446744073709551616.0 + double(m.w[i]);
    return neg ? -d : d;
  }
  float to_float() const { return float(to_double()); }
  operator typename ap_detail::ret_type<W, S>::type() const {
    return static_cast<typename ap_detail::ret_type<W, S>::type>(V.w[0]);
  }
  int length() const { return W; }

  // Bits.
  bool test(int i) const { return ap_detail::test_bit(V, i); }
  bool get_bit(int i) const { return test(i); }
  void set(int i) { set_bit(i, true); }
  void clear(int i) { set_bit(i, false); }
  void set_bit(int i, bool v) {
    ap_detail::assign_bit(V, i, v);
    ap_detail::normalize<W, S>(V);
  }
  void invert(int i) { set_bit(i, !test(i)); }
  bool iszero() const { return ap_detail::is_zero(V); }
  bool sign() const { return is_neg(); }
  bool and_reduce() const {
    for (int i = 0; i < W; ++i)
      if (!test(i)) return false;
    return true;
  }
  bool or_reduce() const { return !iszero(); }
  bool xor_reduce() const {
    bool x = false;
    for (int i = 0; i < W; ++i) x ^= test(i);
    return x;
  }
  int countLeadingZeros() const {
    int n = 0;
    for (int i = W - 1; i >= 0 && !test(i); --i) ++n;
    return n;
  }
  void reverse() {
    rep_t r = ap_detail::zero_words<NW>();
    for (int i = 0; i < W; ++i) ap_detail::assign_bit(r, W - 1 - i, test(i));
    V = r;
    ap_detail::normalize<W, S>(V);
  }
  // Bits hi..lo (hi >= lo) as an unsigned value of W bits; and their assignment.
  ap_int_base<W, false> get_range(int hi, int lo) const {
    ap_int_base<W, false> r;
    for (int i = lo; i <= hi && i < W; ++i) ap_detail::assign_bit(r.V, i - lo, test(i));
    return r;
  }
  template <int W2, bool S2>
  void set_range(int hi, int lo, const ap_int_base<W2, S2>& v) {
    for (int i = lo; i <= hi && i < W; ++i) ap_detail::assign_bit(V, i, v.test(i - lo));
    ap_detail::normalize<W, S>(V);
  }
  ap_int_base<W, false> range(int hi, int lo) const { return get_range(hi, lo); }
  ap_int_base<W, false> range() const { return get_range(W - 1, 0); }
  ap_int_base<W, false> operator()(int hi, int lo) const { return get_range(hi, lo); }
  bool operator[](int i) const { return test(i); }

  // Assignment operators (the result is brought back to this type: low bits kept).
  template <int W2, bool S2>
  ap_int_base& operator+=(const ap_int_base<W2, S2>& o) { return *this = *this + o; }
  template <int W2, bool S2>
  ap_int_base& operator-=(const ap_int_base<W2, S2>& o) { return *this = *this - o; }
  template <int W2, bool S2>
  ap_int_base& operator*=(const ap_int_base<W2, S2>& o) { return *this = *this * o; }
  template <int W2, bool S2>
  ap_int_base& operator/=(const ap_int_base<W2, S2>& o) { return *this = *this / o; }
  template <int W2, bool S2>
  ap_int_base& operator%=(const ap_int_base<W2, S2>& o) { return *this = *this % o; }
  template <int W2, bool S2>
  ap_int_base& operator&=(const ap_int_base<W2, S2>& o) { return *this = *this & o; }
  template <int W2, bool S2>
  ap_int_base& operator|=(const ap_int_base<W2, S2>& o) { return *this = *this | o; }
  template <int W2, bool S2>
  ap_int_base& operator^=(const ap_int_base<W2, S2>& o) { return *this = *this ^ o; }
  template <class T>
  typename ap_detail::enable_if<ap_detail::native<T>::known, ap_int_base&>::type operator+=(T v) {
    return *this += ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(v);
  }
  template <class T>
  typename ap_detail::enable_if<ap_detail::native<T>::known, ap_int_base&>::type operator-=(T v) {
    return *this -= ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(v);
  }
  template <class T>
  typename ap_detail::enable_if<ap_detail::native<T>::known, ap_int_base&>::type operator*=(T v) {
    return *this *= ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(v);
  }
  template <class T>
  typename ap_detail::enable_if<ap_detail::native<T>::known, ap_int_base&>::type operator/=(T v) {
    return *this /= ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(v);
  }
  template <class T>
  typename ap_detail::enable_if<ap_detail::native<T>::known, ap_int_base&>::type operator&=(T v) {
    return *this &= ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(v);
  }
  template <class T>
  typename ap_detail::enable_if<ap_detail::native<T>::known, ap_int_base&>::type operator|=(T v) {
    return *this |= ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(v);
  }
  ap_int_base& operator<<=(int k) { return *this = *this << k; }
  ap_int_base& operator>>=(int k) { return *this = *this >> k; }
  ap_int_base& operator++() { return *this += 1; }
  ap_int_base& operator--() { return *this -= 1; }
  ap_int_base operator++(int) {
    const ap_int_base t = *this;
    ++*this;
    return t;
  }
  ap_int_base operator--(int) {
    const ap_int_base t = *this;
    --*this;
    return t;
  }

  // Shifts keep the type (bits shifted out are lost); a negative count shifts the other way.
  // >> is arithmetic for a signed type.
  ap_int_base operator<<(int k) const {
    if (k < 0) return *this >> -k;
    ap_int_base r;
    r.V = ap_detail::shl(V, k);
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  ap_int_base operator>>(int k) const {
    if (k < 0) return *this << -k;
    ap_int_base r;
    r.V = ap_detail::shr(V, k, is_neg());
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  template <int W2>
  ap_int_base operator<<(const ap_int_base<W2, false>& k) const { return *this << int(k.V.w[0]); }
  template <int W2>
  ap_int_base operator>>(const ap_int_base<W2, false>& k) const { return *this >> int(k.V.w[0]); }
  ap_int_base lrotate(int k) const {
    ap_int_base r;
    for (int i = 0; i < W; ++i) ap_detail::assign_bit(r.V, (i + k % W + W) % W, test(i));
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  ap_int_base rrotate(int k) const { return lrotate(-k); }

  // As Vitis: 0 - x, in the subtraction's result type.
  typename ap_detail::int_rtype<1, false, W, S>::minus operator-() const {
    typedef typename ap_detail::int_rtype<1, false, W, S>::minus R;
    R r(*this);
    r.V = ap_detail::negate(r.V);
    ap_detail::normalize<R::width, true>(r.V);
    return r;
  }
  ap_int_base operator+() const { return *this; }
  ap_int_base operator~() const {
    ap_int_base r;
    r.V = ap_detail::bit_not(V);
    ap_detail::normalize<W, S>(r.V);
    return r;
  }
  bool operator!() const { return iszero(); }

  std::string to_string(int radix = 2, bool sign = S) const;

 private:
  void from_string(const char* s, int radix);
};

template <int W>
struct ap_int : ap_int_base<W, true> {
  typedef ap_int_base<W, true> Base;
  ap_int() {}
  template <class T>
  ap_int(const T& v) : Base(v) {}
  ap_int(const char* s) : Base(s) {}
  ap_int(const char* s, signed char radix) : Base(s, radix) {}
};

template <int W>
struct ap_uint : ap_int_base<W, false> {
  typedef ap_int_base<W, false> Base;
  ap_uint() {}
  template <class T>
  ap_uint(const T& v) : Base(v) {}
  ap_uint(const char* s) : Base(s) {}
  ap_uint(const char* s, signed char radix) : Base(s, radix) {}
};

// ---- construction from double and strings

template <int W, bool S>
ap_int_base<W, S>::ap_int_base(double d) {
  // Truncation toward zero; only the low W bits are kept. NaN and infinities give zero.
  V = ap_detail::zero_words<NW>();
  if (!(d == d) || d - d != 0) return;
  const bool neg = d < 0;
  const double m = neg ? -d : d;
  if (m < 9223372036854775808.0) {
    V = ap_detail::from_u64<NW>(uint64_t(m));
  } else {  // m = mant * 2^(e - 53), an integer
    int e = 0;
    const double f = frexp(m, &e);
    V = ap_detail::shl(ap_detail::from_u64<NW>(uint64_t(ldexp(f, 53))), e - 53);
  }
  if (neg) V = ap_detail::negate(V);
  ap_detail::normalize<W, S>(V);
}

template <int W, bool S>
void ap_int_base<W, S>::from_string(const char* s, int radix) {
  V = ap_detail::zero_words<NW>();
  bool neg = false;
  while (*s == ' ') ++s;
  if (*s == '-' || *s == '+') neg = *s++ == '-';
  if (radix == 0) {
    radix = 10;
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) radix = 16, s += 2;
    else if (s[0] == '0' && (s[1] == 'b' || s[1] == 'B')) radix = 2, s += 2;
    else if (s[0] == '0' && (s[1] == 'o' || s[1] == 'O')) radix = 8, s += 2;
  } else if (radix == 16 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    s += 2;
  }
  for (; *s; ++s) {
    if (*s == '\'' || *s == '_') continue;
    const int d = ap_detail::digit_value(*s);
    if (d >= radix) break;
    V = ap_detail::add(ap_detail::mul(V, ap_detail::from_u64<NW>(uint64_t(radix))), ap_detail::from_u64<NW>(uint64_t(d)));
  }
  if (neg) V = ap_detail::negate(V);
  ap_detail::normalize<W, S>(V);
}

template <int W, bool S>
std::string ap_int_base<W, S>::to_string(int radix, bool sign) const {
  const bool neg = sign && is_neg();
  enum { NX = ap_detail::nwords<W + 1>::value };
  ap_detail::words<NX> m = ap_detail::resize<NX>(V, S && is_neg());
  if (!sign) {  // the W bits read as unsigned
    const ap_detail::words<NX> mask =
        ap_detail::sub(ap_detail::shl(ap_detail::from_u64<NX>(1), W), ap_detail::from_u64<NX>(1));
    for (int i = 0; i < NX; ++i) m.w[i] &= mask.w[i];
  }
  if (neg) m = ap_detail::negate(m);
  // Digits from the last: at most W + 1 of them, then the prefix and the sign.
  char buf[W + 8];
  int at = W + 7;
  buf[at] = 0;
  const ap_detail::words<NX> r = ap_detail::from_u64<NX>(uint64_t(radix));
  do {
    ap_detail::words<NX> q, rem;
    ap_detail::udivmod(m, r, q, rem);
    buf[--at] = "0123456789abcdefghijklmnopqrstuvwxyz"[rem.w[0]];
    m = q;
  } while (!ap_detail::is_zero(m));
  if (radix == 16 || radix == 8 || radix == 2) {
    buf[--at] = radix == 16 ? 'x' : radix == 8 ? 'o' : 'b';
    buf[--at] = '0';
  }
  if (neg) buf[--at] = '-';
  return std::string(buf + at);
}

// ---- binary operators

// An operator with a native integer on either side: the integer as ap_[u]int of its width.
#define MCPL_AP_INT_NATIVE(OP, KIND)                                                        \
  template <int W1, bool S1, class T>                                                          \
  inline typename ap_detail::enable_if<                                                        \
      ap_detail::native<T>::known,                                                             \
      typename ap_detail::int_rtype<W1, S1, ap_detail::native<T>::width,                       \
                                    ap_detail::native<T>::is_signed>::KIND>::type              \
  operator OP(const ap_int_base<W1, S1>& a, T b) {                                             \
    return a OP ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(b);  \
  }                                                                                            \
  template <int W2, bool S2, class T>                                                          \
  inline typename ap_detail::enable_if<                                                        \
      ap_detail::native<T>::known,                                                             \
      typename ap_detail::int_rtype<ap_detail::native<T>::width, ap_detail::native<T>::is_signed, \
                                    W2, S2>::KIND>::type                                       \
  operator OP(T a, const ap_int_base<W2, S2>& b) {                                             \
    return ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(a) OP b;  \
  }
#define MCPL_AP_INT_ARITH(OP, KIND, BODY)                                                       \
  template <int W1, bool S1, int W2, bool S2>                                                  \
  inline typename ap_detail::int_rtype<W1, S1, W2, S2>::KIND operator OP(                      \
      const ap_int_base<W1, S1>& a, const ap_int_base<W2, S2>& b) {                            \
    typedef typename ap_detail::int_rtype<W1, S1, W2, S2>::KIND R;                             \
    const R x(a), y(b);                                                                        \
    R r;                                                                                       \
    BODY;                                                                                      \
    ap_detail::normalize<R::width, R::sign_flag>(r.V);                                         \
    return r;                                                                                  \
  }                                                                                            \
  MCPL_AP_INT_NATIVE(OP, KIND)

MCPL_AP_INT_ARITH(+, plus, r.V = ap_detail::add(x.V, y.V))
MCPL_AP_INT_ARITH(-, minus, r.V = ap_detail::sub(x.V, y.V))
MCPL_AP_INT_ARITH(*, mult, r.V = ap_detail::mul(x.V, y.V))
MCPL_AP_INT_ARITH(&, logic, for (int i = 0; i < R::NW; ++i) r.V.w[i] = x.V.w[i] & y.V.w[i])
MCPL_AP_INT_ARITH(|, logic, for (int i = 0; i < R::NW; ++i) r.V.w[i] = x.V.w[i] | y.V.w[i])
MCPL_AP_INT_ARITH(^, logic, for (int i = 0; i < R::NW; ++i) r.V.w[i] = x.V.w[i] ^ y.V.w[i])
#undef MCPL_AP_INT_ARITH

// Division and remainder truncate toward zero, as C does; they are computed at a width that
// holds both operands, then brought to the result type.
template <int W1, bool S1, int W2, bool S2>
struct ap_int_divide {
  enum { w = AP_MAX(W1, W2) + 2 };
  typedef ap_int_base<w, true> T;
  static void run(const ap_int_base<W1, S1>& a, const ap_int_base<W2, S2>& b, T& q, T& r) {
    const T x(a), y(b);
    ap_detail::divmod(x.V, y.V, true, q.V, r.V);
  }
};
template <int W1, bool S1, int W2, bool S2>
inline typename ap_detail::int_rtype<W1, S1, W2, S2>::div operator/(const ap_int_base<W1, S1>& a,
                                                                   const ap_int_base<W2, S2>& b) {
  typename ap_int_divide<W1, S1, W2, S2>::T q, r;
  ap_int_divide<W1, S1, W2, S2>::run(a, b, q, r);
  return typename ap_detail::int_rtype<W1, S1, W2, S2>::div(q);
}
template <int W1, bool S1, int W2, bool S2>
inline typename ap_detail::int_rtype<W1, S1, W2, S2>::mod operator%(const ap_int_base<W1, S1>& a,
                                                                   const ap_int_base<W2, S2>& b) {
  typename ap_int_divide<W1, S1, W2, S2>::T q, r;
  ap_int_divide<W1, S1, W2, S2>::run(a, b, q, r);
  return typename ap_detail::int_rtype<W1, S1, W2, S2>::mod(r);
}
MCPL_AP_INT_NATIVE(/, div)
MCPL_AP_INT_NATIVE(%, mod)
#undef MCPL_AP_INT_NATIVE

// Comparisons are exact whatever the widths and signedness (both sides are widened to a
// signed type that holds either).
template <int W1, bool S1, int W2, bool S2>
inline int ap_int_compare(const ap_int_base<W1, S1>& a, const ap_int_base<W2, S2>& b) {
  typedef ap_int_base<AP_MAX(W1, W2) + 1, true> T;
  const T x(a), y(b);
  if (ap_detail::equal(x.V, y.V)) return 0;
  return ap_detail::less(x.V, y.V, true) ? -1 : 1;
}
#define MCPL_AP_INT_COMPARE(OP)                                                                \
  template <int W1, bool S1, int W2, bool S2>                                                  \
  inline bool operator OP(const ap_int_base<W1, S1>& a, const ap_int_base<W2, S2>& b) {        \
    return ap_int_compare(a, b) OP 0;                                                          \
  }                                                                                            \
  template <int W1, bool S1, class T>                                                          \
  inline typename ap_detail::enable_if<ap_detail::native<T>::known, bool>::type operator OP(   \
      const ap_int_base<W1, S1>& a, T b) {                                                     \
    return ap_int_compare(a, ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(b)) OP 0; \
  }                                                                                            \
  template <int W2, bool S2, class T>                                                          \
  inline typename ap_detail::enable_if<ap_detail::native<T>::known, bool>::type operator OP(   \
      T a, const ap_int_base<W2, S2>& b) {                                                     \
    return ap_int_compare(ap_int_base<ap_detail::native<T>::width, ap_detail::native<T>::is_signed>(a), b) OP 0; \
  }
MCPL_AP_INT_COMPARE(==)
MCPL_AP_INT_COMPARE(!=)
MCPL_AP_INT_COMPARE(<)
MCPL_AP_INT_COMPARE(<=)
MCPL_AP_INT_COMPARE(>)
MCPL_AP_INT_COMPARE(>=)
#undef MCPL_AP_INT_COMPARE

template <int W, bool S>
inline std::ostream& operator<<(std::ostream& os, const ap_int_base<W, S>& v) {
  const std::ios_base::fmtflags f = os.flags() & std::ios_base::basefield;
  const std::string s = v.to_string(f == std::ios_base::hex ? 16 : f == std::ios_base::oct ? 8 : 10);
  if (f != std::ios_base::hex && f != std::ios_base::oct) return os << s;
  // The stream's own flags say the base: no prefix.
  const bool neg = s[0] == '-';
  if (neg) os << '-';
  return os << s.c_str() + (neg ? 3 : 2);
}

#include "ap_fixed.h"

#endif  // MCPL_AP_INT_H
