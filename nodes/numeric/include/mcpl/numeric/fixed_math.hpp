#pragma once
// The fixed-point maths of the kernels: sqrt, exp, log, sin and cos, atan2, acos, written on
// the ap_[u]fixed API alone (no vendor math library), so that a kernel gives the same bits on
// the CPU, in our C simulation and in a Vitis build. C++14, header-only, no heap, no
// recursion, loops bounded at compile time; the tables are constant arrays initialised from
// literals (ROMs in hardware).
//
// Every function takes and returns one format X = ap_[u]fixed<W, I, ...> with F = W - I >= 1
// fraction bits, computes in a working format with G = 6 guard bits below X's LSB and room
// above for pi and the CORDIC gain, and rounds once into X (with X's own quantisation and
// overflow modes). The measured error is in docs/numerics.md; the tests bound it
// (tests/nodes/numeric).
//
//   sqrt   digit-by-digit integer square root, one bit below X's LSB, then X's rounding
//   exp    2^(x log2 e), with I more guard bits: 2^k by a shift, 2^(j/64) from a 64-entry table, 2^r (r < 1/64) by a
//          Taylor series whose length follows F
//   log    x = m 2^e, m in [1, 2): e ln 2 + ln(1 + j/64) from a table, + ln(1 + z) by a
//          series, z = m / (1 + j/64) - 1 from a table of reciprocals (no divider)
//   sin, cos  reduction to [-pi/2, pi/2], then CORDIC rotation, F + G + 1 steps
//   atan2  CORDIC vectoring, F + G + 1 steps, the left half-plane by a half-turn first
//   acos   atan2(sqrt(1 - v^2), v)
// Out of the domain: sqrt of a negative number is 0; log of a number <= 0 is X's lowest value
// (the stand-in for minus infinity); exp beyond X's range is X's overflow mode's result.
#include "ap_fixed.h"

namespace mcpl {
namespace numeric {
namespace fixed_detail {

static const int G = 6;

#define MCPL_FIXED_EXP2_TABLE /* 2^(j / 64) */ \
  1.0, 1.0108892860517005, 1.0218971486541166, \
  1.0330248790212284, 1.0442737824274138, 1.0556451783605572, \
  1.0671404006768237, 1.0787607977571199, 1.0905077326652577, \
  1.102382583307841, 1.1143867425958924, 1.1265216186082418, \
  1.1387886347566916, 1.1511892299529827, 1.1637248587775775, \
  1.1763969916502812, 1.189207115002721, 1.202156731452703, \
  1.215247359980469, 1.22848053610687, 1.241857812073484, \
  1.255380757024691, 1.2690509571917332, 1.2828700160787783, \
  1.2968395546510096, 1.3109612115247644, 1.3252366431597413, \
  1.339667524053303, 1.3542555469368927, 1.3690024229745905, \
  1.383909881963832, 1.3989796725383112, 1.4142135623730951, \
  1.42961333839197, 1.4451808069770467, 1.460917794180647, \
  1.4768261459394993, 1.4929077282912648, 1.5091644275934228, \
  1.5255981507445384, 1.5422108254079407, 1.559004400237837, \
  1.5759808451078865, 1.593142151342267, 1.6104903319492543, \
  1.6280274218573478, 1.645755478153965, 1.6636765803267364, \
  1.681792830507429, 1.7001063537185235, 1.718619298122478, \
  1.7373338352737062, 1.7562521603732995, 1.7753764925265212, \
  1.7947090750031072, 1.8142521755003989, 1.8340080864093424, \
  1.8539791250833855, 1.8741676341103, 1.8945759815869656, \
  1.9152065613971474, 1.9360617934922943, 1.9571441241754002, \
  1.978456026387951 \

#define MCPL_FIXED_RECIPROCAL_TABLE /* 1 / (1 + j / 64) */ \
  1.0, 0.9846153846153847, 0.9696969696969697, \
  0.9552238805970149, 0.9411764705882353, 0.927536231884058, \
  0.9142857142857143, 0.9014084507042254, 0.8888888888888888, \
  0.8767123287671232, 0.8648648648648649, 0.8533333333333334, \
  0.8421052631578947, 0.8311688311688312, 0.8205128205128205, \
  0.810126582278481, 0.8, 0.7901234567901234, \
  0.7804878048780488, 0.7710843373493976, 0.7619047619047619, \
  0.7529411764705882, 0.7441860465116279, 0.735632183908046, \
  0.7272727272727273, 0.7191011235955056, 0.7111111111111111, \
  0.7032967032967034, 0.6956521739130435, 0.6881720430107527, \
  0.6808510638297872, 0.6736842105263158, 0.6666666666666666, \
  0.6597938144329897, 0.6530612244897959, 0.6464646464646465, \
  0.64, 0.6336633663366337, 0.6274509803921569, \
  0.6213592233009708, 0.6153846153846154, 0.6095238095238096, \
  0.6037735849056604, 0.5981308411214953, 0.5925925925925926, \
  0.5871559633027523, 0.5818181818181818, 0.5765765765765766, \
  0.5714285714285714, 0.5663716814159292, 0.5614035087719298, \
  0.5565217391304348, 0.5517241379310345, 0.5470085470085471, \
  0.5423728813559322, 0.5378151260504201, 0.5333333333333333, \
  0.5289256198347108, 0.5245901639344263, 0.5203252032520326, \
  0.5161290322580645, 0.512, 0.5079365079365079, \
  0.5039370078740157 \

#define MCPL_FIXED_LOG_TABLE /* ln(1 + j / 64) */ \
  0.0, 0.015504186535965254, 0.030771658666753687, \
  0.0458095360312942, 0.06062462181643484, 0.07522342123758753, \
  0.08961215868968714, 0.10379679368164356, 0.11778303565638346, \
  0.13157635778871926, 0.1451820098444979, 0.15860503017663857, \
  0.17185025692665923, 0.184922338494012, 0.19782574332991987, \
  0.21056476910734964, 0.22314355131420976, 0.2355660713127669, \
  0.24783616390458127, 0.25995752443692605, 0.27193371548364176, \
  0.2837681731306446, 0.2954642128938359, 0.3070250352949119, \
  0.3184537311185346, 0.329753286372468, 0.3409265869705932, \
  0.3519764231571782, 0.3629054936893685, 0.37371640979358406, \
  0.38441169891033206, 0.394993808240869, 0.4054651081081644, \
  0.415827895143711, 0.4260843953109001, 0.43623676677491807, \
  0.44628710262841953, 0.4562374334815876, 0.46608972992459924, \
  0.4758459048699639, 0.4855078157817008, 0.4950772667978515, \
  0.5045560107523953, 0.5139457511022343, 0.5232481437645479, \
  0.5324647988694718, 0.5415972824327444, 0.5506471179526623, \
  0.5596157879354227, 0.5685047353526688, 0.5773153650348236, \
  0.5860490450035782, 0.5947071077466928, 0.6032908514380843, \
  0.6118015411059929, 0.6202404097518576, 0.6286086594223741, \
  0.6369074622370692, 0.6451379613735847, 0.6533012720127457, \
  0.661398482245365, 0.6694306539426292, 0.6773988235918061, \
  0.6853040030989194 \

#define MCPL_FIXED_ATAN_TABLE /* atan(2^-i) */ \
  0.7853981633974483, 0.4636476090008061, 0.24497866312686414, \
  0.12435499454676144, 0.06241880999595735, 0.031239833430268277, \
  0.015623728620476831, 0.007812341060101111, 0.0039062301319669718, \
  0.0019531225164788188, 0.0009765621895593195, 0.0004882812111948983, \
  0.00024414062014936177, 0.00012207031189367021, 6.103515617420877e-05, \
  3.0517578115526096e-05, 1.5258789061315762e-05, 7.62939453110197e-06, \
  3.814697265606496e-06, 1.907348632810187e-06, 9.536743164059608e-07, \
  4.7683715820308884e-07, 2.3841857910155797e-07, 1.1920928955078068e-07, \
  5.960464477539055e-08, 2.9802322387695303e-08, 1.4901161193847655e-08, \
  7.450580596923828e-09, 3.725290298461914e-09, 1.862645149230957e-09, \
  9.313225746154785e-10, 4.656612873077393e-10, 2.3283064365386963e-10, \
  1.1641532182693481e-10, 5.820766091346741e-11, 2.9103830456733704e-11, \
  1.4551915228366852e-11, 7.275957614183426e-12, 3.637978807091713e-12, \
  1.8189894035458565e-12, 9.094947017729282e-13, 4.547473508864641e-13, \
  2.2737367544323206e-13, 1.1368683772161603e-13, 5.684341886080802e-14, \
  2.842170943040401e-14, 1.4210854715202004e-14, 7.105427357601002e-15, \
  3.552713678800501e-15, 1.7763568394002505e-15, 8.881784197001252e-16, \
  4.440892098500626e-16, 2.220446049250313e-16, 1.1102230246251565e-16, \
  5.551115123125783e-17, 2.7755575615628914e-17, 1.3877787807814457e-17, \
  6.938893903907228e-18, 3.469446951953614e-18, 1.734723475976807e-18, \
  8.673617379884035e-19, 4.336808689942018e-19, 2.168404344971009e-19, \
  1.0842021724855044e-19 \

#define MCPL_FIXED_INVERSE_TABLE /* 1 / n */ \
  0.0, 1.0, 0.5, \
  0.3333333333333333, 0.25, 0.2, \
  0.16666666666666666, 0.14285714285714285, 0.125, \
  0.1111111111111111, 0.1, 0.09090909090909091, \
  0.08333333333333333, 0.07692307692307693, 0.07142857142857142, \
  0.06666666666666667 \

template <class X>
struct format {
  static_assert(X::width - X::iwidth >= 1, "fixed-point maths needs at least one fraction bit");
  static_assert(X::width - X::iwidth + G <= 120, "fixed-point maths: at most 114 fraction bits");
  static const int W = X::width;
  static const int I = X::iwidth;
  static const int F = X::width - X::iwidth;
  static const int FW = F + G;                            // working fraction bits
  static const int IW = (I > 1 ? I : 1) + 4;              // working integer bits: pi, CORDIC growth, sums
  static const int WK = IW + FW;                          // working width
  static const int STEPS = FW + 1 < 62 ? FW + 1 : 62;     // CORDIC steps
  static const int TERMS = FW / 6 + 2 < 15 ? FW / 6 + 2 : 15;  // series terms, argument below 2^-6
  typedef ap_fixed<WK, IW> T;                // the working format (truncating)
  typedef ap_fixed<WK, IW, AP_RND> Constant;  // its constants, rounded to nearest
};

}  // namespace fixed_detail

template <class X>
X fixed_sqrt(const X& x) {
  typedef fixed_detail::format<X> f;
  static const int WR = f::W + f::F + 4;
  static const int STEPS = (WR + 1) / 2;
  if (x <= 0) return X(0);
  // isqrt(x 2^(2F + 2)) = sqrt(x) 2^(F + 1): one bit more than X keeps, for its rounding.
  ap_fixed<WR + 2 * f::F + 4, WR + 2> scaled = x;
  scaled <<= 2 * f::F + 2;
  const ap_uint<WR> v = scaled;  // the integer x 2^(2F + 2)
  ap_uint<WR + 2> rem = 0, root = 0;
  for (int i = STEPS - 1; i >= 0; --i) {
    rem = (rem << 2) | ((v >> (2 * i)) & 3);
    const ap_uint<WR + 2> trial = (root << 2) | 1;
    root <<= 1;
    if (rem >= trial) {
      rem -= trial;
      root |= 1;
    }
  }
  ap_fixed<WR + f::F + 3, WR + 2> r = root;
  r >>= f::F + 1;
  return X(r);
}

template <class X>
X fixed_exp(const X& x) {
  typedef fixed_detail::format<X> f;
  // 2^k multiplies the error of m by up to 2^(I - 1): I more guard bits keep it below X's LSB.
  static const int FE = f::FW + (f::I > 0 ? f::I : 0);
  typedef ap_fixed<f::IW + FE, f::IW> T;
  typedef ap_fixed<f::IW + FE, f::IW, AP_RND> C;
  static const C exp2_table[64] = {MCPL_FIXED_EXP2_TABLE};
  static const C inverse[16] = {MCPL_FIXED_INVERSE_TABLE};
  static const C log2e = 1.44269504088896340736, ln2 = 0.69314718055994530942;
  const T y = T(x) * log2e;
  const ap_fixed<f::IW + 2, f::IW + 2> k = y;  // floor
  const T frac = y - k;                        // [0, 1)
  const int j = T(frac << 6).to_int();        // its top six bits
  // 2^r = e^(r ln 2) for r = frac - j/64 < 1/64, by Horner's rule on the Taylor series.
  const T t = T(frac - T(T(j) >> 6)) * ln2;
  T p = 1;
  for (int n = FE / 6 + 2 < 15 ? FE / 6 + 2 : 15; n >= 1; --n) p = T(1) + T(T(t * p) * inverse[n]);
  const T m = exp2_table[j] * p;  // in [1, 2)
  // 2^k m; beyond X's range the conversion applies X's overflow mode.
  const int kk = k.to_int();
  typedef ap_fixed<f::IW + FE + f::I + 4, f::IW + f::I + 4> Wide;
  if (kk > f::I + 1) return X(Wide(m) << (f::I + 2));
  if (kk < -(FE + 1)) return X(0);
  return X(kk >= 0 ? Wide(m) << kk : Wide(m) >> -kk);
}

template <class X>
X fixed_log(const X& x) {
  typedef fixed_detail::format<X> f;
  // Wide enough for e ln 2 whatever the exponent of x.
  typedef ap_fixed<f::WK + 8, f::IW + 8> T;
  typedef ap_fixed<f::WK + 8, f::IW + 8, AP_RND> C;
  static const C reciprocal[64] = {MCPL_FIXED_RECIPROCAL_TABLE};
  static const C log1p[64] = {MCPL_FIXED_LOG_TABLE};
  static const C inverse[16] = {MCPL_FIXED_INVERSE_TABLE};
  static const C ln2 = 0.69314718055994530942;
  if (x <= 0) return X(ap_fixed_base<f::W, f::I, X::sign_flag, AP_TRN, AP_SAT, 0>(-1e300));
  // The leading one of x's bits, and m = x 2^-e in [1, 2).
  int lead = 0;
  for (int i = 0; i < f::W; ++i)
    if (x[i]) lead = i;
  const int e = lead - f::F;
  const T m = e >= 0 ? T(T(x) >> e) : T(T(x) << -e);
  const int j = T(T(m - 1) << 6).to_int();
  const T z = T(m * reciprocal[j]) - 1;  // |z| < 2^-6
  // ln(1 + z) = z (1 - z (1/2 - z (1/3 - ...))).
  T s = 0;
  for (int n = f::TERMS; n >= 1; --n) s = inverse[n] - T(z * s);
  s = z * s;
  return X(T(T(e) * ln2) + log1p[j] + s);
}

// sin and cos of one angle, by CORDIC rotation after reduction to [-pi/2, pi/2].
template <class X>
void fixed_sin_cos(const X& angle, X& sine, X& cosine) {
  typedef fixed_detail::format<X> f;
  typedef typename f::T T;
  typedef typename f::Constant C;
  static const C atan_table[64] = {MCPL_FIXED_ATAN_TABLE};
  static const C pi = 3.14159265358979323846, half_pi = 1.57079632679489661923;
  static const C two_pi = 6.28318530717958647692, inv_two_pi = 0.15915494309189533577;
  static const C inv_gain = 0.60725293500888125616944675250492826311239085215009;
  // angle - 2 pi round(angle / 2 pi), then a half turn off when beyond a quarter turn.
  typedef ap_fixed<f::IW + 1, f::IW + 1, AP_RND> Turns;
  const Turns turns = T(T(angle) * inv_two_pi);
  T z = T(angle) - T(turns * two_pi);
  bool flip = false;
  if (z > half_pi) {
    z -= pi;
    flip = true;
  } else if (z < -half_pi) {
    z += pi;
    flip = true;
  }
  T xr = inv_gain, yr = 0;
  for (int i = 0; i < f::STEPS; ++i) {
    const T dx = yr >> i, dy = xr >> i;
    if (z >= 0) {
      xr -= dx;
      yr += dy;
      z -= atan_table[i];
    } else {
      xr += dx;
      yr -= dy;
      z += atan_table[i];
    }
  }
  if (flip) {
    xr = -xr;
    yr = -yr;
  }
  sine = yr;
  cosine = xr;
}

template <class X>
X fixed_sin(const X& a) {
  X s, c;
  fixed_sin_cos(a, s, c);
  return s;
}
template <class X>
X fixed_cos(const X& a) {
  X s, c;
  fixed_sin_cos(a, s, c);
  return c;
}

// The angle of (x, y) in [-pi, pi], by CORDIC vectoring; atan2(0, 0) = 0.
template <class X>
X fixed_atan2(const X& y, const X& x) {
  typedef fixed_detail::format<X> f;
  typedef typename f::T T;
  typedef typename f::Constant C;
  static const C atan_table[64] = {MCPL_FIXED_ATAN_TABLE};
  static const C pi = 3.14159265358979323846;
  T xr = x, yr = y, z = 0;
  if (xr == 0 && yr == 0) return X(0);
  if (xr < 0) {  // a half turn first: atan2(y, x) = atan2(-y, -x) +- pi
    z = yr >= 0 ? T(pi) : T(-pi);
    xr = -xr;
    yr = -yr;
  }
  for (int i = 0; i < f::STEPS; ++i) {
    const T dx = yr >> i, dy = xr >> i;
    if (yr > 0) {
      xr += dx;
      yr -= dy;
      z += atan_table[i];
    } else {
      xr -= dx;
      yr += dy;
      z -= atan_table[i];
    }
  }
  return X(z);
}

template <class X>
X fixed_acos(const X& v) {
  typedef fixed_detail::format<X> f;
  // 1 - v^2 = (1 - v)(1 + v) exactly, and the angle at twice X's precision: near |v| = 1 the
  // slope of acos is unbounded, and a rounded 1 - v^2 would cost half of X's bits.
  typedef ap_fixed<2 * f::F + fixed_detail::G + 4, 4, AP_RND> Y;
  const Y w = v;
  if (w >= 1) return X(0);
  if (w <= -1) return X(ap_fixed<f::F + 4, 4, AP_RND>(3.14159265358979323846));
  const Y s = fixed_sqrt(Y(Y(Y(1) - w) * Y(Y(1) + w)));
  return X(fixed_atan2(s, w));
}

#undef MCPL_FIXED_EXP2_TABLE
#undef MCPL_FIXED_RECIPROCAL_TABLE
#undef MCPL_FIXED_LOG_TABLE
#undef MCPL_FIXED_ATAN_TABLE
#undef MCPL_FIXED_INVERSE_TABLE

}  // namespace numeric
}  // namespace mcpl
