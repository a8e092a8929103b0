// The occupancy picture: the busiest channels' fill level over the run, as SVG.
#include "mcpl/runtime/analysis.hpp"

#include "occupancy_steps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mcpl {

using detail::channel_steps;
using detail::Step;
using detail::trace_end_ns;

namespace {
std::string xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20) o += c;
    }
  }
  return o;
}
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `want` ticks over `range`.
double nice_step(double range, int want) {
  if (range <= 0) return 1;
  const double raw = range / want;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
}  // namespace

std::string occupancy_svg(const Profile& prof, const Trace& trace, std::size_t n) {
  // The busiest channels: mean occupancy relative to depth, then time full.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < prof.channels.size(); ++i)
    if (prof.channels[i].tokens > 0) order.push_back(i);
  auto fill = [&](std::size_t i) {
    const auto& c = prof.channels[i];
    return c.depth > 0 ? c.mean_occupancy / static_cast<double>(c.depth) : 0.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (fill(a) != fill(b)) return fill(a) > fill(b);
    return prof.channels[a].full_share > prof.channels[b].full_share;
  });
  if (order.size() > n) order.resize(n);

  const auto steps = channel_steps(prof, trace);
  const double span_ns = std::max(1.0, trace_end_ns(prof, trace));
  const double span_ms = span_ns / 1e6;
  const int W = 900, left = 56, right = 16, plot_w = W - left - right;
  const int chart_h = 142, plot_h = 78, top_pad = 42, header = 44;
  const int H = header + static_cast<int>(order.size()) * chart_h + (order.empty() ? 30 : 8);

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"11\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" << xml("Channel occupancy over time: graph '" + prof.graph + "'")
    << "</text>\n"
    << "<text x=\"" << left << "\" y=\"34\" fill=\"#555\">" << xml("the " + std::to_string(order.size()) +
                                                                        " channels of largest mean occupancy / depth; shaded: range per pixel, line: "
                                                                        "time-weighted mean, dashed red: depth; sampled at scheduling events" +
                                                                        (trace.truncated ? "; TRACE TRUNCATED" : ""))
    << "</text>\n";
  if (order.empty()) o << "<text x=\"" << left << "\" y=\"" << header + 12 << "\">no channel carried tokens</text>\n";

  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t ci = order[k];
    const auto& c = prof.channels[ci];
    const int y0 = header + static_cast<int>(k) * chart_h;  // chart top
    const int py = y0 + top_pad;                            // plot top
    const double ymax = static_cast<double>(std::max<std::size_t>({c.depth, c.high_water, 1}));
    auto Y = [&](double v) { return py + plot_h - v / ymax * plot_h; };
    auto X = [&](double t_ns) { return left + t_ns / span_ns * plot_w; };
    char title[160];
    std::snprintf(title, sizeof title,
                  "depth %zu, max %zu, mean %.2f (%.0f%% of depth), %llu tokens; producer stalled on FULL %.0f%%, consumer on EMPTY "
                  "%.0f%% of the run",
                  c.depth, c.high_water, c.mean_occupancy, 100 * fill(ci), static_cast<unsigned long long>(c.tokens), 100 * c.full_share,
                  100 * c.empty_share);
    o << "<g>\n<text x=\"" << left << "\" y=\"" << py - 20 << "\" font-weight=\"bold\">" << xml(c.name) << "</text>\n<text x=\"" << left
      << "\" y=\"" << py - 6 << "\" fill=\"#444\">" << xml(title) << "</text>\n";
    o << "<rect x=\"" << left << "\" y=\"" << py << "\" width=\"" << plot_w << "\" height=\"" << plot_h
      << "\" fill=\"#f7f7f7\" stroke=\"#999\" stroke-width=\"0.5\"/>\n";
    // Per pixel column: min, max and time-weighted mean of the step function.
    std::vector<double> lo(static_cast<std::size_t>(plot_w), 1e300), hi(static_cast<std::size_t>(plot_w), -1.0),
        sum(static_cast<std::size_t>(plot_w), 0.0);
    const double bin = span_ns / plot_w;
    auto add = [&](double t0, double t1, double v) {
      if (t1 <= t0) {
        const auto b = static_cast<std::size_t>(std::clamp(t0 / bin, 0.0, plot_w - 1.0));
        lo[b] = std::min(lo[b], v);
        hi[b] = std::max(hi[b], v);
        return;
      }
      auto b0 = static_cast<std::size_t>(std::clamp(t0 / bin, 0.0, plot_w - 1.0));
      auto b1 = static_cast<std::size_t>(std::clamp(t1 / bin, 0.0, plot_w - 1.0));
      for (std::size_t b = b0; b <= b1; ++b) {
        const double s = std::max(t0, static_cast<double>(b) * bin), e = std::min(t1, static_cast<double>(b + 1) * bin);
        if (e > s) sum[b] += v * (e - s);
        lo[b] = std::min(lo[b], v);
        hi[b] = std::max(hi[b], v);
      }
    };
    double t = 0, v = 0;
    for (const auto& s : steps[ci]) {
      const double at = std::min(static_cast<double>(s.at), span_ns);
      add(t, at, v);
      t = at;
      v = s.v;
    }
    add(t, span_ns, v);
    // The range, as one polygon (max along, min back), and the mean as a line; both as steps
    // per pixel, with a point only where the value changes.
    auto edge = [&](const std::vector<double>& val, bool forward) {
      std::ostringstream e;
      const int nb = plot_w;
      if (forward) {
        e << num(left) << "," << num(Y(val[0])) << " ";
        for (int bb = 1; bb < nb; ++bb) {
          const auto i = static_cast<std::size_t>(bb);
          if (val[i] != val[i - 1]) e << num(left + bb) << "," << num(Y(val[i - 1])) << " " << num(left + bb) << "," << num(Y(val[i])) << " ";
        }
        e << num(left + nb) << "," << num(Y(val[static_cast<std::size_t>(nb - 1)])) << " ";
      } else {
        e << num(left + nb) << "," << num(Y(val[static_cast<std::size_t>(nb - 1)])) << " ";
        for (int bb = nb - 1; bb > 0; --bb) {
          const auto i = static_cast<std::size_t>(bb);
          if (val[i] != val[i - 1]) e << num(left + bb) << "," << num(Y(val[i])) << " " << num(left + bb) << "," << num(Y(val[i - 1])) << " ";
        }
        e << num(left) << "," << num(Y(val[0])) << " ";
      }
      return e.str();
    };
    std::vector<double> mean(static_cast<std::size_t>(plot_w));
    for (std::size_t i = 0; i < mean.size(); ++i) {
      mean[i] = std::round(sum[i] / bin * 100) / 100;  // to the pixel's resolution, so equal runs merge
      if (hi[i] < 0) hi[i] = lo[i] = 0;
    }
    o << "<polygon fill=\"#9ec5f0\" stroke=\"none\" points=\"" << edge(hi, true) << edge(lo, false) << "\"/>\n";
    o << "<polyline fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"1\" points=\"" << edge(mean, true) << "\"/>\n";
    // Depth line and the y axis.
    o << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << num(Y(static_cast<double>(c.depth))) << "\" y2=\""
      << num(Y(static_cast<double>(c.depth))) << "\" stroke=\"#d62728\" stroke-width=\"1\" stroke-dasharray=\"5,3\"/>\n";
    o << "<text x=\"" << left - 4 << "\" y=\"" << num(Y(static_cast<double>(c.depth)) + 4) << "\" text-anchor=\"end\" fill=\"#d62728\">"
      << c.depth << "</text>\n<text x=\"" << left - 4 << "\" y=\"" << py + plot_h + 4 << "\" text-anchor=\"end\">0</text>\n";
    // The time axis, in ms.
    const double step = nice_step(span_ms, 10);
    for (double tm = 0; tm <= span_ms + 1e-9; tm += step) {
      const double x = X(tm * 1e6);
      o << "<line x1=\"" << num(x) << "\" x2=\"" << num(x) << "\" y1=\"" << py + plot_h << "\" y2=\"" << py + plot_h + 4
        << "\" stroke=\"#666\"/>\n<text x=\"" << num(x) << "\" y=\"" << py + plot_h + 15 << "\" text-anchor=\"middle\" fill=\"#333\">"
        << (step < 1 ? num(tm) : std::to_string(static_cast<long long>(std::llround(tm)))) << "</text>\n";
    }
    o << "<text x=\"" << left - 4 << "\" y=\"" << py + plot_h + 15 << "\" text-anchor=\"end\" fill=\"#333\">ms</text>\n</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace mcpl
