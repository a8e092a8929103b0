// The kernels with number types that are not floating point, as the HLS build's fixed<W,I>
// will be: a toy binary fixed point whose maths is found by argument-dependent lookup, and a
// strong double wrapper served by a specialisation of numeric::traits. Neither converts
// implicitly to or from double, so a kernel that called std:: maths on S, or mixed in a double
// literal, would not compile; the results must match the double kernels.
#include <cstdint>

#include "geometry_test_support.hpp"

namespace toy {

__extension__ typedef __int128 i128;

// Two's complement fixed point with F fractional bits in 64 bits, rounded to nearest.
template <int F>
class Fixed {
 public:
  constexpr Fixed() = default;
  constexpr explicit Fixed(double v) : raw_(static_cast<std::int64_t>(v * kScale + (v < 0 ? -0.5 : 0.5))) {}
  constexpr explicit operator double() const { return static_cast<double>(raw_) / kScale; }

  friend constexpr Fixed operator+(Fixed a, Fixed b) { return raw(a.raw_ + b.raw_); }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return raw(a.raw_ - b.raw_); }
  friend constexpr Fixed operator-(Fixed a) { return raw(-a.raw_); }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    const i128 p = static_cast<i128>(a.raw_) * b.raw_;
    return raw(static_cast<std::int64_t>((p + (i128{1} << (F - 1))) >> F));
  }
  friend Fixed operator/(Fixed a, Fixed b) {
    if (b.raw_ == 0) {
      ADD_FAILURE() << "a kernel divided by zero";
      return Fixed{};
    }
    return raw(static_cast<std::int64_t>((static_cast<i128>(a.raw_) << F) / b.raw_));
  }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }
  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }

 private:
  static constexpr double kScale = static_cast<double>(std::int64_t{1} << F);
  static constexpr Fixed raw(std::int64_t r) {
    Fixed f;
    f.raw_ = r;
    return f;
  }
  std::int64_t raw_ = 0;
};

// Its maths, found by ADL (a hardware type would use CORDIC or tables; rounding is what counts).
template <int F> Fixed<F> sqrt(Fixed<F> v) { return Fixed<F>(std::sqrt(static_cast<double>(v))); }
template <int F> Fixed<F> sin(Fixed<F> v) { return Fixed<F>(std::sin(static_cast<double>(v))); }
template <int F> Fixed<F> cos(Fixed<F> v) { return Fixed<F>(std::cos(static_cast<double>(v))); }
template <int F> Fixed<F> acos(Fixed<F> v) { return Fixed<F>(std::acos(static_cast<double>(v))); }
template <int F> Fixed<F> atan2(Fixed<F> y, Fixed<F> x) {
  return Fixed<F>(std::atan2(static_cast<double>(y), static_cast<double>(x)));
}
template <int F> Fixed<F> abs(Fixed<F> v) { return v < Fixed<F>{} ? -v : v; }

// A double that only the specialised traits below know how to take a square root of.
struct Strong {
  double v = 0.0;
  constexpr Strong() = default;
  constexpr explicit Strong(double x) : v(x) {}
  friend constexpr Strong operator+(Strong a, Strong b) { return Strong(a.v + b.v); }
  friend constexpr Strong operator-(Strong a, Strong b) { return Strong(a.v - b.v); }
  friend constexpr Strong operator-(Strong a) { return Strong(-a.v); }
  friend constexpr Strong operator*(Strong a, Strong b) { return Strong(a.v * b.v); }
  friend constexpr Strong operator/(Strong a, Strong b) { return Strong(a.v / b.v); }
  friend constexpr bool operator<(Strong a, Strong b) { return a.v < b.v; }
  friend constexpr bool operator>(Strong a, Strong b) { return a.v > b.v; }
  friend constexpr bool operator<=(Strong a, Strong b) { return a.v <= b.v; }
  friend constexpr bool operator>=(Strong a, Strong b) { return a.v >= b.v; }
  friend constexpr bool operator==(Strong a, Strong b) { return a.v == b.v; }
};
inline int strong_math_calls = 0;

}  // namespace toy

template <>
struct mcpl::numeric::traits<toy::Strong> {
  using S = toy::Strong;
  static constexpr S from_double(double v) { return S(v); }
  static constexpr double to_double(S v) { return v.v; }
  static S sqrt(S v) { return ++toy::strong_math_calls, S(std::sqrt(v.v)); }
  static S sin(S v) { return ++toy::strong_math_calls, S(std::sin(v.v)); }
  static S cos(S v) { return ++toy::strong_math_calls, S(std::cos(v.v)); }
  static S acos(S v) { return ++toy::strong_math_calls, S(std::acos(v.v)); }
  static S atan2(S y, S x) { return ++toy::strong_math_calls, S(std::atan2(y.v, x.v)); }
  static S abs(S v) { return ++toy::strong_math_calls, S(std::fabs(v.v)); }
  static constexpr S tiny() { return S(1e-12); }
};

namespace mcpl::geometry::testing {
namespace {

// Runs the kernels in S and in double on the same inputs and returns the largest gap.
template <class S>
double largest_gap_to_double(int cases, std::uint64_t seed) {
  Rng g(seed);
  double worst = 0.0;
  auto note = [&](double a, double b) { worst = std::max(worst, std::abs(a - b)); };
  auto note_iso = [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { worst = std::max(worst, iso_gap(a, b)); };
  for (int i = 0; i < cases; ++i) {
    const Eigen::Isometry3d ea = eigen_random_iso(g), eb = eigen_random_iso(g);
    const Eigen::Vector3d ep = eigen_random_vec(g);
    const double tau = g.uniform();
    const DualQuat<double> da = to_s<double>(ea), db = to_s<double>(eb);
    const DualQuat<S> a = cast<S>(da), b = cast<S>(db);
    const Vec3<S> p = cast<S>(to_s<double>(ep));
    const S t = math::lit<S>(tau);

    note_iso(to_d(a * b), to_d(da * db));
    note_iso(to_d(inverse(a)), to_d(inverse(da)));
    note_iso(to_d(normalise(a)), to_d(normalise(da)));
    const Eigen::Vector3d moved = to_d(transform(a, p)), moved_d = to_d(transform(da, cast<double>(p)));
    worst = std::max(worst, (moved - moved_d).norm());
    note_iso(to_d(dual_quat_from_matrix(to_matrix(a))), ea);
    note_iso(to_isometry(cast<double>(pose_from_matrix(to_matrix(a)))), ea);
    worst = std::max(worst, quat_gap_up_to_sign(to_d(slerp(a.real, b.real, t)), to_d(slerp(da.real, db.real, tau))));
    note_iso(to_d(sclerp(a, b, t)), to_d(sclerp(da, db, tau)));
    note_iso(to_d(from_screw(to_screw(a))), ea);
    note(math::to_double(distance(a, b, math::lit<S>(0.5))), distance(da, db, 0.5));
    S p7[7];
    to_pose7(a, p7);
    note_iso(to_d(dual_quat_from_pose7(p7)), ea);
    note_iso(to_d(a * from_rotation(quat_from_axis_angle(p, t))), to_d(da * from_rotation(quat_from_axis_angle(cast<double>(p), tau))));
    // Random draws: the same engine state gives the same rotation and noise.
    Rng r1(seed + static_cast<std::uint64_t>(i)), r2(seed + static_cast<std::uint64_t>(i));
    worst = std::max(worst, quat_gap_up_to_sign(to_d(random_quat<S>(r1)), to_d(random_quat<double>(r2))));
    note_iso(to_d(perturb(a, r1, math::lit<S>(0.01), math::lit<S>(0.1))), to_d(perturb(da, r2, 0.01, 0.1)));
  }
  return worst;
}

TEST(NumberTypes, FixedPointWithMathsByArgumentDependentLookupMatchesDouble) {
  EXPECT_LT(largest_gap_to_double<toy::Fixed<32>>(300, 501), 1e-7);
}

TEST(NumberTypes, CoarseFixedPointStaysWithinItsResolution) {
  // 20 fractional bits (a resolution of 1e-6): errors of a few hundred units in the last place
  // after a chain of products, square roots and divisions, never a blow-up.
  EXPECT_LT(largest_gap_to_double<toy::Fixed<20>>(300, 502), 5e-4);
}

TEST(NumberTypes, ATypeWithSpecialisedTraitsRoutesAllMathsThroughThem) {
  toy::strong_math_calls = 0;
  EXPECT_LT(largest_gap_to_double<toy::Strong>(100, 503), 1e-12);
  EXPECT_GT(toy::strong_math_calls, 0);
}

TEST(NumberTypes, SmallAngleScrewInterpolationInFixedPointIsFinite) {
  using F = toy::Fixed<20>;
  // The relative rotation is a few units in the last place: the pure-translation branch.
  const DualQuat<double> a = from_rotation_translation(quat_from_axis_angle(Vec3<double>{0, 0, 1}, 0.3), Vec3<double>{0.1, 0.2, 0.3});
  const DualQuat<double> b = a * from_rotation_translation(quat_from_axis_angle(Vec3<double>{1, 0, 0}, 2e-6), Vec3<double>{0.4, 0.0, 0.0});
  const DualQuat<F> mid = sclerp(cast<F>(a), cast<F>(b), math::lit<F>(0.5));
  const Vec3<double> t = cast<double>(translation(mid));
  const Vec3<double> want = translation(sclerp(a, b, 0.5));
  EXPECT_NEAR(t.x, want.x, 1e-4);
  EXPECT_NEAR(t.y, want.y, 1e-4);
  EXPECT_NEAR(t.z, want.z, 1e-4);
}

}  // namespace
}  // namespace mcpl::geometry::testing
