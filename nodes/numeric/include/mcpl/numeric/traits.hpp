#pragma once
// The one number-type layer of the kernels: float, double and ap_[u]fixed plug in here.
//
// A kernel is a template on its number type T and calls only these functions on it (besides
// + - * / and comparisons): numeric::sqrt(x), numeric::exp(x), numeric::lit<T>(0.5), ... For
// float and double they are <cmath>'s; for ap_[u]fixed they are ours (fixed_math.hpp), so the
// CPU build and an HLS build compute the same bits and nothing depends on a vendor library.
// C++14, header-only: an HLS front end takes it as it is.
#include <math.h>

#include "ap_fixed.h"
#include "mcpl/numeric/fixed_math.hpp"

namespace mcpl {
namespace numeric {

namespace adl_detail {
// Poison pills: the unqualified calls below see only the number type's own functions
// (argument-dependent lookup), never <math.h>'s overloads for double.
void sqrt() = delete;
void exp() = delete;
void log() = delete;
void sin() = delete;
void cos() = delete;
void acos() = delete;
void atan2() = delete;
void abs() = delete;
void floor() = delete;
template <class T> T call_sqrt(const T& v) { return sqrt(v); }
template <class T> T call_exp(const T& v) { return exp(v); }
template <class T> T call_log(const T& v) { return log(v); }
template <class T> T call_sin(const T& v) { return sin(v); }
template <class T> T call_cos(const T& v) { return cos(v); }
template <class T> T call_acos(const T& v) { return acos(v); }
template <class T> T call_atan2(const T& y, const T& x) { return atan2(y, x); }
template <class T> T call_abs(const T& v) { return abs(v); }
template <class T> T call_floor(const T& v) { return floor(v); }
}  // namespace adl_detail

// Any other number type: its maths is found beside it (argument-dependent lookup), constants
// are made by T(double) and read back by static_cast<double>. A type can instead specialise
// traits<T> with every member below (before the first kernel is instantiated with it).
template <class T, class Enable = void>
struct traits {
  static constexpr T from_double(double v) { return T(v); }
  static constexpr T from_int(long v) { return T(static_cast<double>(v)); }
  static constexpr double to_double(const T& v) { return static_cast<double>(v); }
  static T sqrt(const T& v) { return adl_detail::call_sqrt(v); }
  static T exp(const T& v) { return adl_detail::call_exp(v); }
  static T log(const T& v) { return adl_detail::call_log(v); }
  static T sin(const T& v) { return adl_detail::call_sin(v); }
  static T cos(const T& v) { return adl_detail::call_cos(v); }
  static T atan2(const T& y, const T& x) { return adl_detail::call_atan2(y, x); }
  static T acos(const T& v) { return adl_detail::call_acos(v); }
  static T abs(const T& v) { return adl_detail::call_abs(v); }
  static T floor(const T& v) { return adl_detail::call_floor(v); }
  static long to_int(const T& v) { return long(to_double(v)); }
  static long round_to_int(const T& v) { return ::lround(to_double(v)); }
  static bool isfinite(const T& v) { return to_double(v) - to_double(v) == 0; }
  static constexpr T tiny() { return T(1e-6); }
};

template <class F>
struct float_traits {
  static constexpr F from_double(double v) { return F(v); }
  static constexpr F from_int(long v) { return F(v); }
  static constexpr double to_double(F v) { return double(v); }
  static F sqrt(F v) { return ::sqrt(v); }
  static F exp(F v) { return ::exp(v); }
  static F log(F v) { return ::log(v); }
  static F sin(F v) { return ::sin(v); }
  static F cos(F v) { return ::cos(v); }
  static F atan2(F y, F x) { return ::atan2(y, x); }
  static F acos(F v) { return ::acos(v); }
  static F abs(F v) { return ::fabs(v); }  // one instruction (a compare and a select otherwise)
  static F floor(F v) { return ::floor(v); }
  static long to_int(F v) { return long(v); }               // toward zero, as a C cast
  static long round_to_int(F v) { return ::lround(v); }     // nearest, ties away from zero
  static bool isfinite(F v) { return __builtin_isfinite(v); }
  // Below this a norm or an angle counts as zero when a kernel chooses between a formula and
  // its limit (small-angle ScLERP, a zero-length axis).
  static constexpr F tiny() { return sizeof(F) <= 4 ? F(1e-6) : F(1e-12); }
};
template <>
struct traits<double> : float_traits<double> {};
template <>
struct traits<long double> : float_traits<long double> {
  static long double sqrt(long double v) { return ::sqrtl(v); }
  static long double exp(long double v) { return ::expl(v); }
  static long double log(long double v) { return ::logl(v); }
  static long double sin(long double v) { return ::sinl(v); }
  static long double cos(long double v) { return ::cosl(v); }
  static long double atan2(long double y, long double x) { return ::atan2l(y, x); }
  static long double acos(long double v) { return ::acosl(v); }
  static long double floor(long double v) { return ::floorl(v); }
  static long double abs(long double v) { return ::fabsl(v); }
  static long round_to_int(long double v) { return ::lroundl(v); }
};
template <>
struct traits<float> : float_traits<float> {
  static float sqrt(float v) { return ::sqrtf(v); }
  static float exp(float v) { return ::expf(v); }
  static float log(float v) { return ::logf(v); }
  static float sin(float v) { return ::sinf(v); }
  static float cos(float v) { return ::cosf(v); }
  static float atan2(float y, float x) { return ::atan2f(y, x); }
  static float acos(float v) { return ::acosf(v); }
  static float floor(float v) { return ::floorf(v); }
  static float abs(float v) { return ::fabsf(v); }
  static long round_to_int(float v) { return ::lroundf(v); }
};

template <class X>
struct fixed_traits {
  static const int F = X::width - X::iwidth;
  static const int I = X::iwidth;
  static X from_double(double v) { return X(v); }
  static X from_int(long v) { return X(v); }  // exact, and no floating point in the hardware
  static double to_double(const X& v) { return v.to_double(); }
  static X sqrt(const X& v) { return fixed_sqrt(v); }
  static X exp(const X& v) { return fixed_exp(v); }
  static X log(const X& v) { return fixed_log(v); }
  static X sin(const X& v) { return fixed_sin(v); }
  static X cos(const X& v) { return fixed_cos(v); }
  static X atan2(const X& y, const X& x) { return fixed_atan2(y, x); }
  static X acos(const X& v) { return fixed_acos(v); }
  static X abs(const X& v) { return v < 0 ? X(-v) : v; }
  static X floor(const X& v) { return X(ap_fixed_base<(I > 0 ? I : 1) + 1, (I > 0 ? I : 1) + 1, true, AP_TRN, AP_WRAP, 0>(v)); }
  static long to_int(const X& v) { return v.to_long(); }
  static long round_to_int(const X& v) { return ap_fixed_base<(I > 0 ? I : 1) + 2, (I > 0 ? I : 1) + 2, true, AP_RND_INF, AP_SAT, 0>(v).to_long(); }
  static bool isfinite(const X&) { return true; }
  // Four units in the last place: a fixed-point zero test must allow for rounding.
  static X tiny() { return X(X(1) >> (F > 2 ? F - 2 : 0)); }
};
template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
struct traits<ap_fixed_base<W, I, S, Q, O, N> > : fixed_traits<ap_fixed_base<W, I, S, Q, O, N> > {};
template <int W, int I, ap_q_mode Q, ap_o_mode O, int N>
struct traits<ap_fixed<W, I, Q, O, N> > : fixed_traits<ap_fixed<W, I, Q, O, N> > {};
template <int W, int I, ap_q_mode Q, ap_o_mode O, int N>
struct traits<ap_ufixed<W, I, Q, O, N> > : fixed_traits<ap_ufixed<W, I, Q, O, N> > {};

// What kernels call.
template <class T> constexpr T lit(double v) { return traits<T>::from_double(v); }
template <class T> constexpr double to_double(const T& v) { return traits<T>::to_double(v); }
// An integer (a pixel index, a count) as T: exact where T can hold it.
template <class T> constexpr T from_int(long v) { return traits<T>::from_int(v); }
template <class T> constexpr T zero() { return traits<T>::from_double(0.0); }
template <class T> constexpr T one() { return traits<T>::from_double(1.0); }
template <class T> constexpr T pi() { return traits<T>::from_double(3.14159265358979323846); }
template <class T> T sqrt(const T& v) { return traits<T>::sqrt(v); }
template <class T> T exp(const T& v) { return traits<T>::exp(v); }
template <class T> T log(const T& v) { return traits<T>::log(v); }
template <class T> T sin(const T& v) { return traits<T>::sin(v); }
template <class T> T cos(const T& v) { return traits<T>::cos(v); }
template <class T> T atan2(const T& y, const T& x) { return traits<T>::atan2(y, x); }
template <class T> T acos(const T& v) { return traits<T>::acos(v); }
template <class T> T abs(const T& v) { return traits<T>::abs(v); }
template <class T> T floor(const T& v) { return traits<T>::floor(v); }
template <class T> long to_int(const T& v) { return traits<T>::to_int(v); }
template <class T> long round_to_int(const T& v) { return traits<T>::round_to_int(v); }
template <class T> bool isfinite(const T& v) { return traits<T>::isfinite(v); }
template <class T> constexpr T tiny() { return traits<T>::tiny(); }
template <class T> constexpr T min(const T& a, const T& b) { return b < a ? b : a; }
template <class T> constexpr T max(const T& a, const T& b) { return a < b ? b : a; }
template <class T> constexpr T clamp(const T& v, const T& lo, const T& hi) { return v < lo ? lo : (hi < v ? hi : v); }
// Whether T is one of the fixed-point types (for conversions that need no double in between).
template <class T>
struct is_fixed {
  static const bool value = false;
};
template <int W, int I, bool S, ap_q_mode Q, ap_o_mode O, int N>
struct is_fixed<ap_fixed_base<W, I, S, Q, O, N> > {
  static const bool value = true;
};
template <int W, int I, ap_q_mode Q, ap_o_mode O, int N>
struct is_fixed<ap_fixed<W, I, Q, O, N> > {
  static const bool value = true;
};
template <int W, int I, ap_q_mode Q, ap_o_mode O, int N>
struct is_fixed<ap_ufixed<W, I, Q, O, N> > {
  static const bool value = true;
};
namespace detail {
template <bool B>
struct enable_if_c {};
template <>
struct enable_if_c<true> {
  typedef void type;
};
template <class A, class B>
struct same_type {
  static const bool value = false;
};
template <class A>
struct same_type<A, A> {
  static const bool value = true;
};
template <class To, class From>
struct enable_if_fixed_pair : enable_if_c<is_fixed<To>::value && is_fixed<From>::value && !same_type<To, From>::value> {};
}  // namespace detail

// Between number types: a no-op within one type; between fixed-point formats by the target's
// quantisation and overflow (exact, whatever the widths); otherwise through double.
namespace detail {
template <class To, class From, class Enable = void>
struct converter {
  static constexpr To run(const From& v) { return lit<To>(to_double(v)); }
};
template <class T>
struct converter<T, T, void> {
  static constexpr T run(const T& v) { return v; }
};
template <class To, class From>
struct converter<To, From, typename enable_if_fixed_pair<To, From>::type> {
  static To run(const From& v) { return To(v); }
};
}  // namespace detail
template <class To, class From> constexpr To convert(const From& v) { return detail::converter<To, From>::run(v); }

}  // namespace numeric
}  // namespace mcpl
