// ap_[u]int against exact integer arithmetic: the widened result types of Vitis and their
// values, exhaustively for small widths, at random for widths beyond one and two words.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "ap_int.h"

namespace mcpl::hw_test {
namespace {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

// The exact value of an ap_[u]int of at most 127 bits.
template <int W, bool S>
i128 value_of(const ap_int_base<W, S>& v) {
  static_assert(W <= 127);
  if constexpr (W <= 64) {
    return S ? i128{static_cast<std::int64_t>(v.V.w[0])} : i128{v.V.w[0]};
  } else {
    const u128 u = (static_cast<u128>(v.V.w[1]) << 64) | v.V.w[0];
    return static_cast<i128>(u);
  }
}

// x brought to W bits: low bits kept, sign-extended when S.
i128 wrap(i128 x, int w, bool s) {
  const u128 m = w >= 128 ? ~static_cast<u128>(0) : (static_cast<u128>(1) << w) - 1;
  u128 u = static_cast<u128>(x) & m;
  if (s && w < 128 && ((u >> (w - 1)) & 1)) u |= ~m;
  return static_cast<i128>(u);
}

constexpr int ext(int w1, bool s1, int w2, bool s2) {
  return (w1 + (s2 && !s1)) > (w2 + (s1 && !s2)) ? (w1 + (s2 && !s1)) : (w2 + (s1 && !s2));
}

template <int W1, bool S1, int W2, bool S2>
void every_pair() {
  using A = ap_int_base<W1, S1>;
  using B = ap_int_base<W2, S2>;
  // Vitis's result types, written out here independently of the header.
  static_assert(decltype(A() + B())::width == ext(W1, S1, W2, S2) + 1 && decltype(A() + B())::sign_flag == (S1 || S2));
  static_assert(decltype(A() - B())::width == ext(W1, S1, W2, S2) + 1 && decltype(A() - B())::sign_flag);
  static_assert(decltype(A() * B())::width == W1 + W2);
  static_assert(decltype(A() / B())::width == W1 + S2);
  static_assert(decltype(A() % B())::width == (W1 < W2 + (!S2 && S1) ? W1 : W2 + (!S2 && S1)));
  static_assert(decltype(A() & B())::width == ext(W1, S1, W2, S2));
  int failures = 0;
  const i128 lo1 = S1 ? -(i128{1} << (W1 - 1)) : 0, hi1 = S1 ? (i128{1} << (W1 - 1)) : (i128{1} << W1);
  const i128 lo2 = S2 ? -(i128{1} << (W2 - 1)) : 0, hi2 = S2 ? (i128{1} << (W2 - 1)) : (i128{1} << W2);
  for (i128 x = lo1; x < hi1; ++x)
    for (i128 y = lo2; y < hi2; ++y) {
      const A a(static_cast<long long>(x));
      const B b(static_cast<long long>(y));
      bool ok = value_of(a) == x && value_of(b) == y;
      ok = ok && value_of(a + b) == x + y && value_of(a - b) == x - y && value_of(a * b) == x * y;
      if (y != 0) {
        ok = ok && value_of(a / b) == wrap(x / y, W1 + S2, S1 || S2);
        ok = ok && value_of(a % b) == wrap(x % y, decltype(a % b)::width, S1);
      }
      constexpr int lw = ext(W1, S1, W2, S2);
      ok = ok && value_of(a & b) == wrap(x & y, lw, S1 || S2) && value_of(a | b) == wrap(x | y, lw, S1 || S2) &&
           value_of(a ^ b) == wrap(x ^ y, lw, S1 || S2);
      ok = ok && (a < b) == (x < y) && (a <= b) == (x <= y) && (a == b) == (x == y) && (a != b) == (x != y) &&
           (a > b) == (x > y) && (a >= b) == (x >= y);
      for (int k = 0; k <= W1 + 1; ++k) {
        ok = ok && value_of(a << k) == wrap(x * (i128{1} << k), W1, S1);
        ok = ok && value_of(a >> k) == (x >= 0 ? x >> k : -((-x + (i128{1} << k) - 1) >> k));  // floor
      }
      ok = ok && value_of(-a) == -x && value_of(~a) == wrap(~x, W1, S1);
      ok = ok && value_of(ap_int_base<3, S2>(a)) == wrap(x, 3, S2);
      if (!ok && failures++ < 5)
        ADD_FAILURE() << "ap_" << (S1 ? "" : "u") << "int<" << W1 << "> " << static_cast<long long>(x) << " and ap_"
                      << (S2 ? "" : "u") << "int<" << W2 << "> " << static_cast<long long>(y);
    }
}

}  // namespace

TEST(ApInt, EveryPairOfSmallValues) {
  every_pair<1, true, 1, true>();
  every_pair<1, false, 3, true>();
  every_pair<3, true, 3, false>();
  every_pair<4, false, 2, false>();
  every_pair<5, true, 4, true>();
  every_pair<6, false, 5, true>();
  every_pair<2, true, 6, false>();
}

TEST(ApInt, WideValuesAtRandom) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 20000; ++i) {
    const i128 x = static_cast<i128>(rng()) << 60 >> (rng() % 64) | static_cast<i128>(rng() >> 4);
    const i128 y = static_cast<std::int64_t>(rng()) >> (rng() % 60);
    const ap_int<126> a(static_cast<long long>(x >> 64));
    const ap_int<126> hi = a << 64;
    const ap_int<126> full = hi + ap_uint<64>(static_cast<unsigned long long>(x));
    ASSERT_TRUE(value_of(full) == wrap(x, 126, true));
    const ap_int<64> b(static_cast<long long>(y));
    ASSERT_TRUE(value_of(full + b) == wrap(x, 126, true) + y);
    ASSERT_TRUE(value_of(full - b) == wrap(x, 126, true) - y);
    if (y != 0) {
      ASSERT_TRUE(value_of(full / b) == wrap(x, 126, true) / y);
      ASSERT_TRUE(value_of(full % b) == wrap(x, 126, true) % y);
    }
    const ap_int<60> c(static_cast<long long>(y >> 4));
    ASSERT_TRUE(value_of(c * b) == i128{y >> 4} * y);
    ASSERT_TRUE((full < b) == (wrap(x, 126, true) < y));
  }
}

TEST(ApInt, ThreeWordProductsRoundTrip) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 500; ++i) {
    const ap_int<100> a = (ap_int<100>(static_cast<long long>(rng())) << 40) + ap_uint<40>(rng() >> 24);
    ap_int<90> b = (ap_int<90>(static_cast<long long>(rng())) << 30) + ap_uint<30>(rng() >> 34);
    if (b == 0) b = 1;
    const auto p = a * b;  // 190 bits
    static_assert(decltype(p)::width == 190);
    ASSERT_TRUE(p / b == a);
    ASSERT_TRUE(p % b == 0);
    ASSERT_TRUE((p + b) % b == 0 && (p - a * b) == 0);
  }
}

// Two-word products and quotients take the native 128-bit path where the compiler has one; the
// 32-bit-limb product and the restoring divider are the fallback. Both must give the same bits,
// on operands of every length (sparse high words, all ones, a divisor larger than the dividend).
TEST(ApInt, NativeAndFallbackWordArithmeticAgree) {
  std::mt19937_64 rng(23);
  const auto draw = [&] {
    ap_detail::words<2> v;
    for (int i = 0; i < 2; ++i) {
      const std::uint64_t r = rng();
      switch (rng() % 4) {
        case 0: v.w[i] = 0; break;
        case 1: v.w[i] = ~std::uint64_t{0}; break;
        case 2: v.w[i] = r >> (rng() % 64); break;
        default: v.w[i] = r;
      }
    }
    return v;
  };
  for (int i = 0; i < 200000; ++i) {
    const ap_detail::words<2> a = draw();
    ap_detail::words<2> b = draw();
    const ap_detail::words<2> p = ap_detail::mul(a, b), pl = ap_detail::mul_loop(a, b);
    ASSERT_TRUE(ap_detail::equal(p, pl)) << i;
    if (ap_detail::is_zero(b)) b.w[0] = 1 + (rng() % 1000);
    ap_detail::words<2> q, r, ql, rl;
    ap_detail::udivmod(a, b, q, r);
    ap_detail::udivmod_loop(a, b, ql, rl);
    ASSERT_TRUE(ap_detail::equal(q, ql) && ap_detail::equal(r, rl)) << i;
  }
  // Division by zero: all ones and the dividend, on every path.
  const ap_detail::words<2> a = draw(), z = ap_detail::zero_words<2>();
  ap_detail::words<2> q, r;
  ap_detail::udivmod(a, z, q, r);
  EXPECT_TRUE(q.w[0] == ~std::uint64_t{0} && q.w[1] == ~std::uint64_t{0} && ap_detail::equal(r, a));
}

TEST(ApInt, StringsAndPrinting) {
  EXPECT_EQ(ap_int<16>("0x7fff").to_int(), 32767);
  EXPECT_EQ(ap_int<16>("-1234").to_int(), -1234);
  EXPECT_EQ(ap_uint<8>("0b1010_0101").to_uint(), 0xa5u);
  EXPECT_EQ(ap_uint<8>("ff", 16).to_uint(), 255u);
  const ap_uint<200> two150 = ap_uint<200>(1) << 150;
  EXPECT_EQ(two150.to_string(10), "1427247692705959881058285969449495136382746624");
  EXPECT_EQ(ap_uint<200>("1427247692705959881058285969449495136382746624") == two150, true);
  EXPECT_EQ(ap_int<8>(-5).to_string(10), "-5");
  EXPECT_EQ(ap_int<8>(-5).to_string(16, false), "0xfb");
  std::ostringstream os;
  os << ap_int<12>(-100) << " " << std::hex << ap_uint<12>(255);
  EXPECT_EQ(os.str(), "-100 ff");
}

TEST(ApInt, BitsAndRanges) {
  ap_uint<8> x = 0xa5;
  EXPECT_TRUE(x[0] && !x[1] && x[7]);
  EXPECT_EQ(x.range(7, 4).to_uint(), 0xau);
  x.set_range(3, 0, ap_uint<4>(0x3));
  EXPECT_EQ(x.to_uint(), 0xa3u);
  x.set_bit(7, false);
  EXPECT_EQ(x.to_uint(), 0x23u);
  EXPECT_EQ(x.countLeadingZeros(), 2);
  EXPECT_TRUE(x.or_reduce() && !x.and_reduce() && x.xor_reduce());
  x.reverse();
  EXPECT_EQ(x.to_uint(), 0xc4u);
  EXPECT_EQ(x.lrotate(4).to_uint(), 0x4cu);
  ap_int<4> s = 7;
  ++s;
  EXPECT_EQ(s.to_int(), -8);  // wraps
  EXPECT_EQ((ap_int<8>(-128) >> 3).to_int(), -16);
  EXPECT_EQ((ap_uint<8>(128) >> 3).to_int(), 16);
  EXPECT_EQ((ap_int<8>(3) << -1).to_int(), 1);  // a negative count shifts the other way
}

TEST(ApInt, NativeOperandsAndConversions) {
  const ap_int<8> a = 100;
  static_assert(decltype(a + 1)::width == 33);
  static_assert(decltype(1u * a)::width == 40);
  EXPECT_EQ((a * -3).to_int(), -300);
  EXPECT_TRUE(a == 100 && 100 == a && a < 101);
  const long long n = a;  // the implicit conversion Vitis has
  EXPECT_EQ(n, 100);
  EXPECT_EQ(ap_int<8>(-2.9).to_int(), -2);  // from double: toward zero
  EXPECT_EQ(ap_int<8>(300.0).to_int(), 44);  // then the low 8 bits
  EXPECT_EQ(ap_int<70>(1e20).to_double(), 1e20);
  EXPECT_EQ(ap_uint<4>(ap_int<8>(-1)).to_uint(), 15u);
}

}  // namespace mcpl::hw_test
