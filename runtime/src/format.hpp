#pragma once
// Number formatting shared by the profile's tables and the profile report.
#include <cstdio>
#include <string>

namespace mcpl::detail {

// A share as "  12.3%".
inline std::string pct(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%5.1f%%", 100.0 * share);
  return b;
}
// Nanoseconds as milliseconds, "12.345".
inline std::string ms(double ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", ns / 1e6);
  return b;
}

}  // namespace mcpl::detail
