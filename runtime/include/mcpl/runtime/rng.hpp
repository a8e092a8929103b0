#pragma once
// Per-process and per-token random streams. A stream is named by a 64-bit key derived from the
// graph seed and the process's stream name, so its draws do not depend on the executor, the
// thread count or the schedule. xoshiro256** with a splitmix64 seeder: small, fast, and the
// same bits on every platform (std distributions are not, so the few draws we need are here).
//
// The engine is also the random source of the HLS kernels (a lowered design draws the same
// numbers as the CPU run it is checked against), so this header is C++14 with no allocation;
// hash_name, which the HLS side does not need, is C++17 only.
#include <math.h>
#include <stdint.h>

#include <cstdint>
#if __cplusplus >= 201703L
#include <string_view>
#endif

namespace mcpl {

constexpr std::uint64_t splitmix64(std::uint64_t& x) noexcept {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

#if __cplusplus >= 201703L
// FNV-1a, for turning stream names into keys.
constexpr std::uint64_t hash_name(std::string_view s) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}
#endif

constexpr std::uint64_t mix_keys(std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t x = a ^ (b + 0x9e3779b97f4a7c15ULL + (a << 6) + (a >> 2));
  return splitmix64(x);
}

__extension__ typedef unsigned __int128 uint128_t;

class Rng {
 public:
  using result_type = std::uint64_t;

  constexpr Rng() noexcept : Rng(0) {}
  constexpr explicit Rng(std::uint64_t seed) noexcept { reseed(seed); }

  constexpr void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x);
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~result_type(0); }

  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>((*this)() >> 11) * (1.0 / 9007199254740992.0); }  // 2^-53
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift, unbiased enough for n << 2^64).
  std::uint64_t below(std::uint64_t n) noexcept {
    return static_cast<std::uint64_t>((static_cast<uint128_t>((*this)()) * n) >> 64);
  }
  // Standard normal by Box-Muller (one of the pair; simple and reproducible).
  double normal() noexcept {
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = uniform();
    return ::sqrt(-2.0 * ::log(u1)) * ::cos(6.283185307179586476925 * u2);
  }
  double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
};

}  // namespace mcpl
