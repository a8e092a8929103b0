#pragma once
// The number-type layer of the geometry kernels: the project's one traits layer,
// mcpl::numeric (nodes/numeric/include/mcpl/numeric/traits.hpp), under the names the kernels
// use.
//
// Every kernel in mcpl/geometry is a template on its number type S. The kernels never call
// std:: maths on S and never write a literal of type S directly: they go through these
// functions (math::sqrt, math::sin, math::lit<S>(0.5), ...), which forward to
// numeric::traits<S>. float, double and long double are served by <math.h>, ap_[u]fixed by our
// fixed-point maths. Any other type plugs in one of two ways:
//
//  1. Argument-dependent lookup (nothing to write here): the primary numeric::traits calls
//     sqrt, sin, cos, acos, atan2, abs unqualified, so functions declared beside the type in
//     its own namespace are found; constants are made by S(double) and read back by
//     static_cast<double>(S). tiny<S>() defaults to 1e-6 converted to S.
//  2. Specialising numeric::traits<S> (before the first kernel is instantiated with S).
//
// The kernels use only + - * / unary minus and < <= > >= on S besides these functions.
// C++14, as the HLS front end reads it.
#include "mcpl/numeric/traits.hpp"

namespace mcpl {
namespace geometry {
namespace math {

template <class S>
using Traits = numeric::traits<S>;

// S, in a position where it is not deduced: a vector times a scalar takes its S from the
// vector, and a scalar of another type (a fixed-point product is wider than its factors) is
// brought to S first.
template <class S>
struct scalar {
  typedef S type;
};

using numeric::abs;
using numeric::acos;
using numeric::atan2;
using numeric::clamp;
using numeric::convert;
using numeric::cos;
using numeric::lit;
using numeric::max;
using numeric::min;
using numeric::one;
using numeric::pi;
using numeric::sin;
using numeric::sqrt;
using numeric::tiny;
using numeric::to_double;
using numeric::zero;

}  // namespace math
}  // namespace geometry
}  // namespace mcpl
