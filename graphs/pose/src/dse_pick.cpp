// --pick (mcpl/pose/dse.hpp): criteria over time, energy, power and accuracy, and the point that
// meets them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "mcpl/pose/dse.hpp"

namespace mcpl::pose {

namespace {

// The units each quantity accepts, as factors to its own (ms, mJ, W, cm).
const std::map<std::string, std::map<std::string, double>>& units() {
  static const std::map<std::string, std::map<std::string, double>> u{
      {"time", {{"", 1}, {"ms", 1}, {"s", 1000}, {"us", 1e-3}, {"ns", 1e-6}}},
      {"energy", {{"", 1}, {"mj", 1}, {"j", 1000}, {"uj", 1e-3}}},
      {"power", {{"", 1}, {"w", 1}, {"mw", 1e-3}}},
      {"accuracy", {{"", 1}, {"cm", 1}, {"mm", 0.1}, {"m", 100}}},
  };
  return u;
}

double value(const DsePoint& p, const std::string& q) {
  if (q == "time") return p.ms_per_iteration;
  if (q == "energy") return p.mj_per_iteration;
  if (q == "power") return p.watts;
  return p.accuracy.error_cm;
}
const char* unit(const std::string& q) { return q == "time" ? "ms" : q == "energy" ? "mJ" : q == "power" ? "W" : "cm"; }

std::string describe(const PickCriterion& c) {
  std::ostringstream s;
  s << c.quantity;
  if (c.minimise) s << " as small as possible";
  else s << " <= " << c.bound << " " << unit(c.quantity);
  return s.str();
}

}  // namespace

std::vector<PickCriterion> parse_pick(const std::string& text) {
  std::vector<PickCriterion> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--pick: '" + item + "' is not quantity=value (time=10ms, energy=min, power=4W, accuracy=1cm)");
    std::string q = item.substr(0, eq), v = item.substr(eq + 1);
    const auto u = units().find(q);
    if (u == units().end()) throw std::invalid_argument("--pick: unknown quantity '" + q + "' in '" + item + "' (time, energy, power or accuracy)");
    PickCriterion c;
    c.quantity = q;
    if (v == "min") {
      c.minimise = true;
    } else {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(v, &used);
      } catch (const std::exception&) {
        throw std::invalid_argument("--pick: '" + item + "': '" + v + "' is not a number with a unit, nor min");
      }
      std::string suffix = v.substr(used);
      std::transform(suffix.begin(), suffix.end(), suffix.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      const auto f = u->second.find(suffix);
      if (f == u->second.end()) throw std::invalid_argument("--pick: '" + item + "': unknown unit '" + v.substr(used) + "' for " + q);
      if (!std::isfinite(x) || x <= 0) throw std::invalid_argument("--pick: '" + item + "': the bound must be a positive number");
      c.bound = x * f->second;
    }
    for (const PickCriterion& o : out)
      if (o.quantity == q) throw std::invalid_argument("--pick: " + q + " is given twice");
    out.push_back(c);
  }
  if (out.empty()) throw std::invalid_argument("--pick: no criterion (time=10ms, energy=min, power=4W, accuracy=1cm)");
  return out;
}

std::optional<std::size_t> pick(const std::vector<DsePoint>& pts, const std::vector<PickCriterion>& criteria, std::string& why) {
  bool truth = false;
  for (const DsePoint& p : pts)
    if (p.usable() && p.accuracy.has_truth) truth = true;
  for (const PickCriterion& c : criteria)
    if (c.quantity == "accuracy" && !truth) {
      why = "--pick asks for accuracy, but the frame has no ground truth to measure it against";
      return std::nullopt;
    }
  std::vector<std::size_t> ok;
  std::size_t usable = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].usable()) continue;
    ++usable;
    bool meets = true;
    for (const PickCriterion& c : criteria)
      if (!c.minimise && !(value(pts[i], c.quantity) <= c.bound)) meets = false;
    if (meets) ok.push_back(i);
  }
  if (usable == 0) {
    why = "no configuration of the sweep fits the device without deadlocking";
    return std::nullopt;
  }
  if (ok.empty()) {
    std::ostringstream s;
    s << "no configuration meets";
    bool first = true;
    for (const PickCriterion& c : criteria)
      if (!c.minimise) {
        s << (first ? " " : " and ") << describe(c);
        first = false;
      }
    s << ";";
    // The best any usable point does on each bound, alone.
    for (const PickCriterion& c : criteria) {
      if (c.minimise) continue;
      const DsePoint* best = nullptr;
      for (const DsePoint& p : pts)
        if (p.usable() && (!best || value(p, c.quantity) < value(*best, c.quantity))) best = &p;
      char line[256];
      std::snprintf(line, sizeof line, " the best %s is %.3g %s (%s)", c.quantity.c_str(), value(*best, c.quantity), unit(c.quantity), best->config.name().c_str());
      s << line << (value(*best, c.quantity) <= c.bound ? ", which misses another bound;" : ";");
    }
    why = s.str();
    why.pop_back();
    return std::nullopt;
  }
  // The order of preference: the "min" criteria as given, then energy, time, error.
  std::vector<std::string> order;
  for (const PickCriterion& c : criteria)
    if (c.minimise) order.push_back(c.quantity);
  for (const char* q : {"energy", "time", "accuracy"})
    if (std::find(order.begin(), order.end(), q) == order.end() && (truth || std::string(q) != "accuracy")) order.push_back(q);
  return *std::min_element(ok.begin(), ok.end(), [&](std::size_t a, std::size_t b) {
    for (const std::string& q : order) {
      const double x = value(pts[a], q), y = value(pts[b], q);
      if (x != y) return x < y;
    }
    return a < b;
  });
}

}  // namespace mcpl::pose
