#pragma once
// Burst<T>: b consecutive tokens of one stream handed over as one (1 <= b <= kBurstMax), and
// Each<F>, which turns a per-token kernel into a per-burst one.
//
// A stream in hardware moves one token a cycle; on a CPU every hand-over costs a push, a pop and
// now and then a wake, which a kernel of a few microseconds does not hide. A graph whose stages
// all move the same number of tokens per firing can carry its streams in bursts instead: the
// same kernels on the same tokens in the same order, so the same results, with b times fewer
// hand-overs. A burst of 1 is the hardware's stream, token for token.
//
// Every burst of a stream has the same length b (the graph's builder chooses a b that divides
// the tokens per firing of its set-level stages), so token j of burst n is token n * b + j of
// the stream: what Each gives a kernel as its firing index.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "mcpl/runtime/adapters.hpp"

namespace mcpl {

inline constexpr std::size_t kBurstMax = 8;

template <class T>
struct Burst {
  std::uint32_t size = 0;
  std::array<T, kBurstMax> items{};

  // A copy or a move takes the burst's tokens only: a burst of 1 costs what a token does.
  Burst() = default;
  Burst(const Burst& o) : size(o.size) { std::copy_n(o.items.begin(), size, items.begin()); }
  Burst(Burst&& o) noexcept(std::is_nothrow_move_assignable_v<T>) : size(o.size) { std::move(o.items.begin(), o.items.begin() + size, items.begin()); }
  Burst& operator=(const Burst& o) {
    size = o.size;
    std::copy_n(o.items.begin(), size, items.begin());
    return *this;
  }
  Burst& operator=(Burst&& o) noexcept(std::is_nothrow_move_assignable_v<T>) {
    size = o.size;
    std::move(o.items.begin(), o.items.begin() + size, items.begin());
    return *this;
  }
  ~Burst() = default;

  void push_back(T v) { items[size++] = std::move(v); }
  T& operator[](std::size_t j) noexcept { return items[j]; }
  const T& operator[](std::size_t j) const noexcept { return items[j]; }
  T* begin() noexcept { return items.data(); }
  T* end() noexcept { return items.data() + size; }
  const T* begin() const noexcept { return items.data(); }
  const T* end() const noexcept { return items.data() + size; }
};

// The largest burst of at most `most` tokens (and kBurstMax) that divides `tokens`: every
// burst of a stream of `tokens` per firing is then full.
inline std::size_t burst_dividing(std::size_t tokens, std::size_t most = kBurstMax) {
  if (most > kBurstMax) most = kBurstMax;
  for (std::size_t b = most; b > 1; --b)
    if (tokens % b == 0) return b;
  return 1;
}

// A burst's firing as the firings of its tokens: the kernel sees each token's own index in the
// stream; the work each declares is added up, and so are the counts.
inline Firing token_firing(const Firing& burst, std::size_t burst_size, std::size_t j) {
  return Firing{burst.index * burst_size + j};
}
inline void add_firing(Firing& burst, const Firing& token) {
  burst.work += token.work;
  if (!token.counted) return;
  for (std::size_t k = 0; k < burst.counts.size(); ++k) burst.counts[k] += token.counts[k];
  burst.counted = true;
}

// Each<F>: O f(I&&, Firing&) applied to every token of a burst, in order.
template <class F>
struct Each {
  F f;
  template <class I>
  auto operator()(Burst<I>&& in, Firing& at) {
    using O = std::remove_cvref_t<decltype(f(std::move(in.items[0]), at))>;
    Burst<O> out;
    out.size = in.size;
    for (std::size_t j = 0; j < in.size; ++j) {
      Firing t = token_firing(at, in.size, j);
      out.items[j] = f(std::move(in.items[j]), t);
      add_firing(at, t);
    }
    return out;
  }
};

}  // namespace mcpl
