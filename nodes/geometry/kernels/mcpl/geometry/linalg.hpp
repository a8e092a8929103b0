#pragma once
// The small fixed-size linear algebra the geometry kernels need: a 3-vector and 3x3 / 4x4
// matrices held as plain row-major arrays. No Eigen (see eigen.hpp for the interop), no heap,
// loops of fixed length, number type S (see math.hpp).
#include "mcpl/geometry/math.hpp"

namespace mcpl {
namespace geometry {

template <class S>
struct Vec3 {
  S x = math::zero<S>();
  S y = math::zero<S>();
  S z = math::zero<S>();
};

template <class S> constexpr Vec3<S> operator+(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class S> constexpr Vec3<S> operator-(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S> constexpr Vec3<S> operator-(const Vec3<S>& a) { return {-a.x, -a.y, -a.z}; }
template <class S> constexpr Vec3<S> operator*(typename math::scalar<S>::type s, const Vec3<S>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class S> constexpr Vec3<S> operator*(const Vec3<S>& a, typename math::scalar<S>::type s) { return {a.x * s, a.y * s, a.z * s}; }

template <class S> constexpr S dot(const Vec3<S>& a, const Vec3<S>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class S> constexpr Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class S> constexpr S squared_norm(const Vec3<S>& a) { return dot(a, a); }
template <class S> S norm(const Vec3<S>& a) { return math::sqrt(dot(a, a)); }

// a / |a|; a vector shorter than tiny<S>() gives `fallback` (by default the x axis).
template <class S>
Vec3<S> normalise(const Vec3<S>& a, const Vec3<S>& fallback = {math::one<S>(), math::zero<S>(), math::zero<S>()}) {
  const S n = norm(a);
  if (!(math::tiny<S>() < n)) return fallback;
  const S inv = math::one<S>() / n;
  return a * inv;
}

// Row-major 3x3: m[row][col].
template <class S>
struct Mat3 {
  S m[3][3];
  constexpr S& operator()(int r, int c) { return m[r][c]; }
  constexpr const S& operator()(int r, int c) const { return m[r][c]; }
  static constexpr Mat3 identity() {
    Mat3 a{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a.m[r][c] = r == c ? math::one<S>() : math::zero<S>();
    return a;
  }
};

// Row-major 4x4 homogeneous transform: m[row][col], the translation in column 3.
template <class S>
struct Mat4 {
  S m[4][4];
  constexpr S& operator()(int r, int c) { return m[r][c]; }
  constexpr const S& operator()(int r, int c) const { return m[r][c]; }
  static constexpr Mat4 identity() {
    Mat4 a{};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a.m[r][c] = r == c ? math::one<S>() : math::zero<S>();
    return a;
  }
};

template <class S> constexpr Vec3<S> operator*(const Mat3<S>& a, const Vec3<S>& v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
          a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}

template <class S> constexpr Mat3<S> operator*(const Mat3<S>& a, const Mat3<S>& b) {
  Mat3<S> c{};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      S acc = math::zero<S>();
      for (int j = 0; j < 3; ++j) acc = acc + a.m[r][j] * b.m[j][k];
      c.m[r][k] = acc;
    }
  return c;
}

template <class S> constexpr Mat4<S> operator*(const Mat4<S>& a, const Mat4<S>& b) {
  Mat4<S> c{};
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) {
      S acc = math::zero<S>();
      for (int j = 0; j < 4; ++j) acc = acc + a.m[r][j] * b.m[j][k];
      c.m[r][k] = acc;
    }
  return c;
}

template <class S> constexpr Mat3<S> transpose(const Mat3<S>& a) {
  Mat3<S> t{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.m[r][c] = a.m[c][r];
  return t;
}

// Number-type conversion (through double).
template <class T, class S> constexpr Vec3<T> cast(const Vec3<S>& a) {
  return {math::convert<T>(a.x), math::convert<T>(a.y), math::convert<T>(a.z)};
}
template <class T, class S> constexpr Mat3<T> cast(const Mat3<S>& a) {
  Mat3<T> b{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) b.m[r][c] = math::convert<T>(a.m[r][c]);
  return b;
}
template <class T, class S> constexpr Mat4<T> cast(const Mat4<S>& a) {
  Mat4<T> b{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) b.m[r][c] = math::convert<T>(a.m[r][c]);
  return b;
}

}  // namespace geometry
}  // namespace mcpl
