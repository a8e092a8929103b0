#pragma once
// A JSON value read as a whole number of a C++ integer type, or none when it is not one or does
// not fit. nlohmann's get<int>() of a number such as 1e300 converts a double out of int's range,
// which is undefined behaviour (fuzzing found it in our readers); every reader of a count, an
// id or a size from JSON goes through this instead. A float with no fraction (3.0) counts.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

namespace mcpl::io {

template <class Int>
std::optional<Int> json_whole(const nlohmann::json& v) {
  static_assert(std::numeric_limits<Int>::is_integer, "json_whole reads integers");
  using L = std::numeric_limits<Int>;
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(L::max())) return std::nullopt;
    return static_cast<Int>(u);
  }
  if (v.is_number_integer()) {
    const std::int64_t s = v.get<std::int64_t>();
    if (L::is_signed ? (s < static_cast<std::int64_t>(L::min()) || (sizeof(Int) < 8 && s > static_cast<std::int64_t>(L::max())))
                     : (s < 0 || static_cast<std::uint64_t>(s) > static_cast<std::uint64_t>(L::max())))
      return std::nullopt;
    return static_cast<Int>(s);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    // Both bounds exact in a double: min - 1 rounds to min for 64 bits, which the > excludes.
    const double lo = static_cast<double>(L::min()) - 1.0, hi = static_cast<double>(L::max()) + 1.0;
    if (!std::isfinite(d) || d != std::floor(d) || !(d > lo && d < hi)) return std::nullopt;
    return static_cast<Int>(d);
  }
  return std::nullopt;
}

}  // namespace mcpl::io
