#pragma once
// A number format as synth.yaml names it ("float", "double", "ap_fixed<16,4>",
// "ap_ufixed<12,2,AP_RND,AP_SAT>"), read and checked on the host: the widths and the modes that
// our ap_fixed.h (and Vitis) accept.
#include <charconv>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

namespace mcpl::numeric {

struct FormatName {
  enum class Kind { floating, fixed, ufixed } kind = Kind::floating;
  std::string name;       // as written
  int width = 64, integer = 0;
  std::string quantisation = "AP_TRN", overflow = "AP_WRAP";
};

// The format, or the reason it is not one (in `why`).
inline std::optional<FormatName> parse_format_name(const std::string& text, std::string& why) {
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) s += c;
  FormatName f;
  f.name = text;
  if (s == "float" || s == "double") {
    f.width = s == "float" ? 32 : 64;
    return f;
  }
  const bool u = s.rfind("ap_ufixed<", 0) == 0;
  if (!u && s.rfind("ap_fixed<", 0) != 0) {
    why = "not a number format (float, double, ap_fixed<W,I[,Q[,O]]> or ap_ufixed<W,I[,Q[,O]]>)";
    return std::nullopt;
  }
  if (s.back() != '>') {
    why = "no closing '>'";
    return std::nullopt;
  }
  f.kind = u ? FormatName::Kind::ufixed : FormatName::Kind::fixed;
  std::vector<std::string> args;
  std::string cur;
  for (std::size_t i = s.find('<') + 1; i + 1 < s.size(); ++i) {
    if (s[i] == ',') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += s[i];
    }
  }
  args.push_back(cur);
  if (args.size() < 2 || args.size() > 5) {
    why = "takes 2 to 5 arguments <W, I, Q, O, N>";
    return std::nullopt;
  }
  // A whole number and nothing else ("-", "5-3" and "--5" are not: found by fuzzing, where
  // std::stoi threw its own unhelpful error on them).
  auto integer = [&](const std::string& a, int& out) {
    if (a.empty() || a.size() > 6) return false;
    const char* end = a.data() + a.size();
    const auto [at, ec] = std::from_chars(a.data(), end, out);
    return ec == std::errc() && at == end;
  };
  if (!integer(args[0], f.width) || f.width < 1 || f.width > 1024) {
    why = "the width W must be a whole number from 1 to 1024 (got '" + args[0] + "')";
    return std::nullopt;
  }
  if (!integer(args[1], f.integer) || f.integer < -1024 || f.integer > 1024) {
    why = "the integer bits I must be a whole number from -1024 to 1024 (got '" + args[1] + "')";
    return std::nullopt;
  }
  static const char* kQ[] = {"AP_TRN", "AP_TRN_ZERO", "AP_RND", "AP_RND_ZERO", "AP_RND_INF", "AP_RND_MIN_INF", "AP_RND_CONV"};
  static const char* kO[] = {"AP_WRAP", "AP_SAT", "AP_SAT_ZERO", "AP_SAT_SYM", "AP_WRAP_SM"};
  auto one_of = [](const std::string& a, const auto& names) {
    for (const char* n : names)
      if (a == n) return true;
    return false;
  };
  if (args.size() > 2) {
    if (!one_of(args[2], kQ)) {
      why = "unknown quantisation mode '" + args[2] + "'";
      return std::nullopt;
    }
    f.quantisation = args[2];
  }
  if (args.size() > 3) {
    if (!one_of(args[3], kO)) {
      why = "unknown overflow mode '" + args[3] + "'";
      return std::nullopt;
    }
    f.overflow = args[3];
  }
  int n = 0;
  if (args.size() > 4 && (!integer(args[4], n) || n < 0)) {
    why = "the saturation bits N must be a whole number, 0 or more";
    return std::nullopt;
  }
  return f;
}

}  // namespace mcpl::numeric
