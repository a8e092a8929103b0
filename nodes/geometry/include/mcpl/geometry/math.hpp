#pragma once
// The number-type layer of the geometry kernels.
//
// Every kernel in mcpl/geometry is a template on its number type S. The kernels never call
// std:: maths on S and never write a literal of type S directly: they go through the functions
// of this namespace (math::sqrt, math::sin, math::lit<S>(0.5), ...), which forward to
// math::Traits<S>. float, double and long double are served by <cmath> here. Any other type
// (the fixed<W,I> of the HLS build, a test's toy fixed point) plugs in one of two ways:
//
//  1. Argument-dependent lookup (nothing to write here): the primary Traits calls sqrt, sin,
//     cos, acos, atan2, abs unqualified, so functions declared beside the type in its own
//     namespace are found; constants are made by S(double) and read back by
//     static_cast<double>(S). tiny<S>() defaults to 1e-6 converted to S.
//  2. Specialising math::Traits<S> (before the first kernel is instantiated with S): every
//     member below, e.g. to call hls::sqrt, to use a CORDIC, or to choose the threshold
//     tiny() at a few units in the last place of a narrow format.
//
// The kernels use only + - * / unary minus and < <= > >= on S besides these functions.
#include <cmath>
#include <type_traits>

namespace mcpl::geometry::math {

namespace adl_detail {
// Poison pills: unqualified calls below see only the number type's own functions (ADL), never
// an enclosing namespace's overloads.
void sqrt() = delete;
void sin() = delete;
void cos() = delete;
void acos() = delete;
void atan2() = delete;
void abs() = delete;
template <class S> S call_sqrt(S v) { return sqrt(v); }
template <class S> S call_sin(S v) { return sin(v); }
template <class S> S call_cos(S v) { return cos(v); }
template <class S> S call_acos(S v) { return acos(v); }
template <class S> S call_atan2(S y, S x) { return atan2(y, x); }
template <class S> S call_abs(S v) { return abs(v); }
}  // namespace adl_detail

// Primary template: any number type whose maths is found by ADL.
template <class S, class Enable = void>
struct Traits {
  static constexpr S from_double(double v) { return S(v); }
  static constexpr double to_double(S v) { return static_cast<double>(v); }
  static S sqrt(S v) { return adl_detail::call_sqrt(v); }
  static S sin(S v) { return adl_detail::call_sin(v); }
  static S cos(S v) { return adl_detail::call_cos(v); }
  static S acos(S v) { return adl_detail::call_acos(v); }
  static S atan2(S y, S x) { return adl_detail::call_atan2(y, x); }
  static S abs(S v) { return adl_detail::call_abs(v); }
  // Below this a norm or an angle counts as zero when a kernel chooses between a general
  // formula and its limit (small-angle ScLERP, zero-length axes, slerp of near-equal inputs).
  static constexpr S tiny() { return S(1e-6); }
};

// The built-in floating-point types.
template <class S>
struct Traits<S, std::enable_if_t<std::is_floating_point_v<S>>> {
  static constexpr S from_double(double v) { return static_cast<S>(v); }
  static constexpr double to_double(S v) { return static_cast<double>(v); }
  static S sqrt(S v) { return std::sqrt(v); }
  static S sin(S v) { return std::sin(v); }
  static S cos(S v) { return std::cos(v); }
  static S acos(S v) { return std::acos(v); }
  static S atan2(S y, S x) { return std::atan2(y, x); }
  static S abs(S v) { return std::fabs(v); }
  static constexpr S tiny() {
    if constexpr (sizeof(S) <= 4) return static_cast<S>(1e-6);
    else return static_cast<S>(1e-12);
  }
};

// What the kernels call.
template <class S> constexpr S lit(double v) { return Traits<S>::from_double(v); }
template <class S> constexpr double to_double(S v) { return Traits<S>::to_double(v); }
template <class S> constexpr S zero() { return Traits<S>::from_double(0.0); }
template <class S> constexpr S one() { return Traits<S>::from_double(1.0); }
template <class S> constexpr S pi() { return Traits<S>::from_double(3.14159265358979323846); }
template <class S> constexpr S tiny() { return Traits<S>::tiny(); }

template <class S> S sqrt(S v) { return Traits<S>::sqrt(v); }
template <class S> S sin(S v) { return Traits<S>::sin(v); }
template <class S> S cos(S v) { return Traits<S>::cos(v); }
template <class S> S acos(S v) { return Traits<S>::acos(v); }
template <class S> S atan2(S y, S x) { return Traits<S>::atan2(y, x); }
template <class S> S abs(S v) { return Traits<S>::abs(v); }

// Generic helpers built from comparisons only.
template <class S> constexpr S min(S a, S b) { return b < a ? b : a; }
template <class S> constexpr S max(S a, S b) { return a < b ? b : a; }
template <class S> constexpr S clamp(S v, S lo, S hi) { return v < lo ? lo : (hi < v ? hi : v); }

// Convert between number types through double (float <-> double <-> fixed).
template <class T, class S> constexpr T convert(S v) { return lit<T>(to_double(v)); }

}  // namespace mcpl::geometry::math
