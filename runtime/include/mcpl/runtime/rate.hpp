#pragma once
// A port's rate: tokens per firing of its process, as a reduced fraction. A firing is whatever
// unit of work the process chooses (one token for a per-particle stage, one iteration for a
// stage that reads a whole particle set); the balance equations of the graph's channels
// (describe.hpp: rates_of) turn the rates into firings and tokens per iteration.
#include <cstdint>
#include <numeric>
#include <string>

namespace mcpl {

struct Rate {
  std::int64_t num = 0;  // 0: not declared
  std::int64_t den = 1;

  constexpr Rate() = default;
  constexpr Rate(std::int64_t n, std::int64_t d = 1) : num(n), den(d) { reduce(); }

  constexpr bool declared() const noexcept { return num > 0; }
  double value() const noexcept { return static_cast<double>(num) / static_cast<double>(den); }
  std::string str() const { return den == 1 ? std::to_string(num) : std::to_string(num) + "/" + std::to_string(den); }

  friend constexpr Rate operator*(Rate a, Rate b) noexcept {
    // Cross-reduce first so the products stay small.
    const std::int64_t g1 = std::gcd(a.num, b.den), g2 = std::gcd(b.num, a.den);
    return Rate((a.num / (g1 ? g1 : 1)) * (b.num / (g2 ? g2 : 1)), (a.den / (g2 ? g2 : 1)) * (b.den / (g1 ? g1 : 1)));
  }
  friend constexpr Rate operator/(Rate a, Rate b) noexcept { return a * Rate(b.den, b.num); }
  friend constexpr bool operator==(Rate a, Rate b) noexcept { return a.num == b.num && a.den == b.den; }

 private:
  constexpr void reduce() noexcept {
    if (den < 0) {
      num = -num;
      den = -den;
    }
    const std::int64_t g = std::gcd(num, den);
    if (g > 1) {
      num /= g;
      den /= g;
    }
    if (num == 0) den = 1;
  }
};

}  // namespace mcpl
