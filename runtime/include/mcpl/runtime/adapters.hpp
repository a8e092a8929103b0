#pragma once
// The four shapes of most stages, written once: a process is a kind, a kernel call and its
// ports' rates, and its loop lives here instead of in every stage.
//
//   Map<I, O, F>          one token in, one out:           O f(I&&, Firing&)
//   Zip<O, F, I...>       one token from each input, one out (1 to 4 inputs, some may be left
//                         out at construction):            O f(std::optional<I>&&..., Firing&)
//   Gather<T, O, F>       one token from each of k inputs, one out: O f(std::vector<T>&, Firing&)
//   Broadcast<T>          one token in, a copy to each of k outputs
//
// Each declares its ports' rates (1 per firing), so the graph's description (describe.hpp)
// solves their firings per iteration. F is called on the process's own copy, so a kernel with
// scratch memory (a raster core's depth buffer) keeps it between firings.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "mcpl/runtime/errors.hpp"
#include "mcpl/runtime/process.hpp"

namespace mcpl {

// What a kernel call sees of its process: the token's index in the stage's input stream (its
// position before a replicate() split it) and where to declare the firing's work, for the
// service record's declared clock, and the counts of what it did (for models of other hardware).
struct Firing {
  std::uint64_t index = 0;
  std::chrono::nanoseconds work{0};
  std::array<std::uint32_t, 4> counts{};  // Process::declare_counts
  bool counted = false;
  void declare(std::chrono::nanoseconds d) noexcept { work += d; }
  void count(std::uint32_t a, std::uint32_t b = 0, std::uint32_t c = 0, std::uint32_t d = 0) noexcept {
    counts = {a, b, c, d};
    counted = true;
  }
};

namespace detail {
// What every adapter does after its kernel call.
inline void finish_firing(Process& p, const Firing& at) {
  p.declare_work(at.work);
  if (at.counted) p.declare_counts(at.counts);
}
}  // namespace detail

template <class I, class O, class F>
class Map final : public Process {
 public:
  In<I> in{this, "in"};
  Out<O> out{this, "out"};
  Map(std::string kind, F f) : kind_(std::move(kind)), f_(std::move(f)) {
    in.set_rate(Rate(1));
    out.set_rate(Rate(1));
  }
  std::string kind() const override { return kind_; }
  Task run() override {
    while (auto v = co_await in.read()) {
      Firing at{in.index()};
      O o = f_(std::move(*v), at);  // named: GCC 12 mishandles non-trivial temporaries in co_await
      detail::finish_firing(*this, at);
      co_await out.write(std::move(o));
    }
  }

 private:
  std::string kind_;
  F f_;
};

// Inputs named in `names`; an empty name leaves that input out (f gets std::nullopt for it), so
// one zip serves a stage whose inputs depend on the graph (a weight merger with or without a
// pairwise datastream). The first input must be present: it sets the pace and ends the stream.
template <class O, class F, class... I>
class Zip final : public Process {
  static constexpr std::size_t N = sizeof...(I);
  static_assert(N >= 1 && N <= 4, "Zip takes 1 to 4 inputs");

 public:
  std::tuple<std::unique_ptr<In<I>>...> ins;
  Out<O> out{this, "out"};
  Zip(std::string kind, const std::array<std::string, N>& names, F f) : kind_(std::move(kind)), f_(std::move(f)) {
    make_ports(names, std::index_sequence_for<I...>{});
    if (!std::get<0>(ins)) throw GraphError("zip '" + kind_ + "': its first input must be present");
    out.set_rate(Rate(1));
  }
  std::string kind() const override { return kind_; }
  template <std::size_t K>
  auto& input() {
    return *std::get<K>(ins);
  }
  Task run() override {
    for (;;) {
      std::tuple<std::optional<I>...> v;
      std::uint64_t index = 0;
      // Unrolled by hand: a co_await cannot sit in a lambda or a fold.
      std::get<0>(v) = co_await std::get<0>(ins)->read();
      if (!std::get<0>(v)) co_return;
      index = std::get<0>(ins)->index();
      if constexpr (N > 1)
        if (std::get<1>(ins)) {
          std::get<1>(v) = co_await std::get<1>(ins)->read();
          if (!std::get<1>(v)) co_return;
        }
      if constexpr (N > 2)
        if (std::get<2>(ins)) {
          std::get<2>(v) = co_await std::get<2>(ins)->read();
          if (!std::get<2>(v)) co_return;
        }
      if constexpr (N > 3)
        if (std::get<3>(ins)) {
          std::get<3>(v) = co_await std::get<3>(ins)->read();
          if (!std::get<3>(v)) co_return;
        }
      Firing at{index};
      O o = std::apply([&](auto&&... x) { return f_(std::move(x)..., at); }, std::move(v));
      detail::finish_firing(*this, at);
      co_await out.write(std::move(o));
    }
  }

 private:
  template <std::size_t... K>
  void make_ports(const std::array<std::string, N>& names, std::index_sequence<K...>) {
    ((names[K].empty() ? void() : (std::get<K>(ins) = std::make_unique<In<I>>(this, names[K]), std::get<K>(ins)->set_rate(Rate(1)))), ...);
  }
  std::string kind_;
  F f_;
};

template <class T, class O, class F>
class Gather final : public Process {
 public:
  std::vector<std::unique_ptr<In<T>>> ins;
  Out<O> out{this, "out"};
  // Inputs prefix0 .. prefix(k-1).
  Gather(std::string kind, std::size_t k, const std::string& prefix, F f) : kind_(std::move(kind)), f_(std::move(f)) {
    if (k == 0) throw GraphError("gather '" + kind_ + "': needs at least one input");
    for (std::size_t j = 0; j < k; ++j) {
      ins.push_back(std::make_unique<In<T>>(this, prefix + std::to_string(j)));
      ins.back()->set_rate(Rate(1));
    }
    out.set_rate(Rate(1));
  }
  std::string kind() const override { return kind_; }
  Task run() override {
    std::vector<T> v(ins.size());
    for (;;) {
      for (std::size_t j = 0; j < ins.size(); ++j) {
        auto t = co_await ins[j]->read();
        if (!t) co_return;
        v[j] = std::move(*t);
      }
      Firing at{ins[0]->index()};
      O o = f_(v, at);
      detail::finish_firing(*this, at);
      co_await out.write(std::move(o));
    }
  }

 private:
  std::string kind_;
  F f_;
};

template <class T>
class Broadcast final : public Process {
 public:
  In<T> in{this, "in"};
  std::vector<std::unique_ptr<Out<T>>> outs;
  // Outputs named in `names`, each written a copy of every token, in that order.
  Broadcast(std::string kind, const std::vector<std::string>& names) : kind_(std::move(kind)) {
    if (names.empty()) throw GraphError("broadcast '" + kind_ + "': needs at least one output");
    in.set_rate(Rate(1));
    for (const std::string& n : names) {
      outs.push_back(std::make_unique<Out<T>>(this, n));
      outs.back()->set_rate(Rate(1));
    }
  }
  std::string kind() const override { return kind_; }
  Task run() override {
    while (auto v = co_await in.read()) {
      for (std::size_t j = 0; j + 1 < outs.size(); ++j) {
        T copy = *v;
        co_await outs[j]->write(std::move(copy));
      }
      co_await outs.back()->write(std::move(*v));
    }
  }

 private:
  std::string kind_;
};

}  // namespace mcpl
