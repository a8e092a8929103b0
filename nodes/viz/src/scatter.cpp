// The scatter plot (mcpl/viz/scatter.hpp): one layout, drawn twice (SVG text, OpenCV picture).
#include "mcpl/viz/scatter.hpp"

#include "mcpl/io/atomic_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace mcpl::viz {

namespace {

struct Rgb {
  int r, g, b;
};
// Distinct on white, colour-blind safe (Okabe-Ito).
const Rgb kPalette[] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {240, 228, 66}, {0, 0, 0}};
Rgb colour(std::size_t g) { return kPalette[g % (sizeof kPalette / sizeof kPalette[0])]; }

// Ticks at 1, 2 or 5 times a power of ten, about five over [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double k : {1.0, 2.0, 5.0, 10.0})
    if (k * mag >= raw) {
      step = k * mag;
      break;
    }
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) out.push_back(std::abs(t) < 1e-12 * span ? 0.0 : t);
  return out;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Ticks of a logarithmic axis over [10^lo, 10^hi]: 1, 2 and 5 per decade, or 1 alone when that
// would be crowded.
std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> out;
  const bool crowded = hi - lo > 3;
  for (int d = static_cast<int>(std::floor(lo)); d <= static_cast<int>(std::ceil(hi)); ++d)
    for (double k : {1.0, 2.0, 5.0}) {
      if (crowded && k != 1.0) continue;
      const double v = k * std::pow(10.0, d);
      if (std::log10(v) >= lo - 1e-9 && std::log10(v) <= hi + 1e-9) out.push_back(v);
    }
  return out;
}

// Text widths are estimated, the same for both pictures, so both place labels alike.
constexpr double kLabelCharWidth = 6.4, kLegendCharWidth = 7.2, kLabelHeight = 13;

struct Label {
  const ScatterPoint* point;
  double x, y;  // baseline start, in pixels
  bool moved;   // away from its point: drawn with a leader line
};

struct Layout {
  double x0, x1, y0, y1;  // data range shown (x as log10 on a logarithmic axis)
  bool log_x = false;
  double left = 80, right = 200, top = 50, bottom = 60;  // margins; the legend sits on the right
  int w, h;
  std::vector<double> xticks, yticks;  // in data units
  std::vector<Label> labels;
  double tx(double x) const { return log_x ? std::log10(x) : x; }
  double px(double x) const { return left + (tx(x) - x0) / (x1 - x0) * (w - left - right); }
  double py(double y) const { return h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom); }
};

// Each label beside its point where it overlaps no label placed before it; failing that, above
// or below, further out, with a leader line.
void place_labels(const ScatterPlot& p, Layout& l) {
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> taken;
  const double ax0 = l.left, ax1 = l.w - l.right, ay1 = l.top, ay0 = l.h - l.bottom;
  for (const auto& q : p.points) {
    if (q.label.empty()) continue;
    const double w = kLabelCharWidth * static_cast<double>(q.label.size());
    const double cx = l.px(q.x), cy = l.py(q.y);
    std::vector<std::pair<double, double>> tries{{9, -6}, {9, 14}, {-9 - w, -6}, {-9 - w, 14}};
    for (int k = 1; k <= 8; ++k) {
      tries.push_back({9, -6 - 16.0 * k});
      tries.push_back({9, 14 + 16.0 * k});
      tries.push_back({-9 - w, -6 - 16.0 * k});
    }
    Label best{&q, cx + 9, cy - 6, false};
    for (std::size_t i = 0; i < tries.size(); ++i) {
      const Box b{cx + tries[i].first, cy + tries[i].second - kLabelHeight + 3, cx + tries[i].first + w, cy + tries[i].second + 3};
      if (b.x0 < ax0 || b.x1 > ax1 || b.y0 < ay1 || b.y1 > ay0) continue;
      bool clash = false;
      for (const Box& t : taken) clash = clash || (b.x0 < t.x1 && t.x0 < b.x1 && b.y0 < t.y1 && t.y0 < b.y1);
      if (clash) continue;
      best = {&q, cx + tries[i].first, cy + tries[i].second, i >= 4};
      taken.push_back(b);
      break;
    }
    l.labels.push_back(best);
  }
}

Layout layout(const ScatterPlot& p) {
  for (const auto& q : p.points) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) throw std::invalid_argument("scatter plot '" + p.title + "': a point is not finite");
    if (q.group >= p.groups.size()) throw std::invalid_argument("scatter plot '" + p.title + "': a point names group " + std::to_string(q.group) + " of " + std::to_string(p.groups.size()));
    if (p.log_x && !(q.x > 0)) throw std::invalid_argument("scatter plot '" + p.title + "': x = " + number(q.x) + " on a logarithmic axis");
  }
  Layout l;
  l.w = p.width;
  l.h = p.height;
  l.log_x = p.log_x;
  std::size_t longest = p.marked_name.size();
  for (const std::string& g : p.groups) longest = std::max(longest, g.size());
  l.right = std::max(120.0, 45 + kLegendCharWidth * static_cast<double>(longest));
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!p.points.empty()) {
    x0 = x1 = l.tx(p.points.front().x);
    y0 = y1 = p.points.front().y;
    for (const auto& q : p.points) {
      x0 = std::min(x0, l.tx(q.x));
      x1 = std::max(x1, l.tx(q.x));
      y0 = std::min(y0, q.y);
      y1 = std::max(y1, q.y);
    }
  }
  const auto pad = [](double& a, double& b) {
    const double s = b - a > 0 ? b - a : std::max(1e-9, std::abs(a) * 0.1 + 1e-9);
    a -= 0.06 * s;
    b += 0.06 * s;
  };
  pad(x0, x1);
  pad(y0, y1);
  l.x0 = x0;
  l.x1 = x1;
  l.y0 = y0;
  l.y1 = y1;
  l.xticks = l.log_x ? log_ticks(x0, x1) : ticks(x0, x1);
  l.yticks = ticks(y0, y1);
  place_labels(p, l);
  return l;
}

std::vector<const ScatterPoint*> front(const ScatterPlot& p) {
  std::vector<const ScatterPoint*> f;
  for (const auto& q : p.points)
    if (q.marked) f.push_back(&q);
  std::stable_sort(f.begin(), f.end(), [](auto* a, auto* b) { return a->x < b->x; });
  return f;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

}  // namespace

std::string scatter_svg(const ScatterPlot& p) {
  const Layout l = layout(p);
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << l.w << "\" height=\"" << l.h << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << l.w / 2.0 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << escape(p.title) << "</text>\n";
  const double ax0 = l.left, ax1 = l.w - l.right, ay0 = l.h - l.bottom, ay1 = l.top;
  s << "<rect x=\"" << ax0 << "\" y=\"" << ay1 << "\" width=\"" << ax1 - ax0 << "\" height=\"" << ay0 - ay1 << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double t : l.xticks)
    s << "<line x1=\"" << l.px(t) << "\" y1=\"" << ay0 << "\" x2=\"" << l.px(t) << "\" y2=\"" << ay1 << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << l.px(t) << "\" y=\"" << ay0 + 16 << "\" text-anchor=\"middle\">" << number(t) << "</text>\n";
  for (double t : l.yticks)
    s << "<line x1=\"" << ax0 << "\" y1=\"" << l.py(t) << "\" x2=\"" << ax1 << "\" y2=\"" << l.py(t) << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << ax0 - 6 << "\" y=\"" << l.py(t) + 4 << "\" text-anchor=\"end\">" << number(t) << "</text>\n";
  s << "<text x=\"" << (ax0 + ax1) / 2 << "\" y=\"" << l.h - 18 << "\" text-anchor=\"middle\">" << escape(p.x_label) << "</text>\n"
    << "<text transform=\"translate(18," << (ay0 + ay1) / 2 << ") rotate(-90)\" text-anchor=\"middle\">" << escape(p.y_label) << "</text>\n";
  const auto f = front(p);
  if (p.join_marked && f.size() > 1) {
    s << "<polyline fill=\"none\" stroke=\"#333\" stroke-dasharray=\"5,3\" points=\"";
    for (const auto* q : f) s << l.px(q->x) << "," << l.py(q->y) << " ";
    s << "\"/>\n";
  }
  for (const auto& q : p.points) {
    const Rgb c = colour(q.group);
    s << "<circle cx=\"" << l.px(q.x) << "\" cy=\"" << l.py(q.y) << "\" r=\"4\" fill=\"rgb(" << c.r << "," << c.g << "," << c.b << ")\" fill-opacity=\"0.75\"/>";
    if (q.marked) s << "<circle cx=\"" << l.px(q.x) << "\" cy=\"" << l.py(q.y) << "\" r=\"7\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\"/>";
    s << "\n";
  }
  for (const Label& t : l.labels) {
    if (t.moved)
      s << "<line x1=\"" << l.px(t.point->x) << "\" y1=\"" << l.py(t.point->y) << "\" x2=\"" << (t.x < l.px(t.point->x) ? t.x + kLabelCharWidth * t.point->label.size() : t.x)
        << "\" y2=\"" << t.y - 4 << "\" stroke=\"#888\" stroke-width=\"0.8\"/>";
    s << "<text x=\"" << t.x << "\" y=\"" << t.y << "\" font-size=\"11\">" << escape(t.point->label) << "</text>\n";
  }
  double ly = l.top + 10;
  for (std::size_t g = 0; g < p.groups.size(); ++g, ly += 20) {
    const Rgb c = colour(g);
    s << "<circle cx=\"" << ax1 + 20 << "\" cy=\"" << ly << "\" r=\"5\" fill=\"rgb(" << c.r << "," << c.g << "," << c.b << ")\"/><text x=\"" << ax1 + 32
      << "\" y=\"" << ly + 4 << "\">" << escape(p.groups[g]) << "</text>\n";
  }
  s << "<circle cx=\"" << ax1 + 20 << "\" cy=\"" << ly << "\" r=\"7\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\"/><text x=\"" << ax1 + 32 << "\" y=\"" << ly + 4
    << "\">" << escape(p.marked_name) << "</text>\n</svg>\n";
  return s.str();
}

void write_scatter_png(const ScatterPlot& p, const std::string& png) {
  const Layout l = layout(p);
  cv::Mat m(l.h, l.w, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto pt = [&](double x, double y) { return cv::Point(static_cast<int>(std::lround(l.px(x))), static_cast<int>(std::lround(l.py(y)))); };
  const auto bgr = [](Rgb c) { return cv::Scalar(c.b, c.g, c.r); };
  const int ax0 = static_cast<int>(l.left), ax1 = static_cast<int>(l.w - l.right), ay0 = static_cast<int>(l.h - l.bottom), ay1 = static_cast<int>(l.top);
  const auto text = [&](const std::string& t, cv::Point at, double scale, bool centre = false, bool right = false) {
    int base = 0;
    const cv::Size sz = cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    if (centre) at.x -= sz.width / 2;
    if (right) at.x -= sz.width;
    cv::putText(m, t, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  };
  for (double t : l.xticks) {
    const int x = static_cast<int>(std::lround(l.px(t)));
    cv::line(m, {x, ay0}, {x, ay1}, cv::Scalar(221, 221, 221), 1);
    text(number(t), {x, ay0 + 18}, 0.4, true);
  }
  for (double t : l.yticks) {
    const int y = static_cast<int>(std::lround(l.py(t)));
    cv::line(m, {ax0, y}, {ax1, y}, cv::Scalar(221, 221, 221), 1);
    text(number(t), {ax0 - 6, y + 4}, 0.4, false, true);
  }
  cv::rectangle(m, {ax0, ay1}, {ax1, ay0}, cv::Scalar(68, 68, 68), 1);
  text(p.title, {l.w / 2, 26}, 0.55, true);
  text(p.x_label, {(ax0 + ax1) / 2, l.h - 18}, 0.45, true);
  {  // the y label, turned
    int base = 0;
    const cv::Size sz = cv::getTextSize(p.y_label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base);
    cv::Mat t(sz.height + base + 4, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(t, p.y_label, {2, sz.height + 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
    cv::Mat r;
    cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y = std::clamp((ay0 + ay1) / 2 - r.rows / 2, 0, l.h - r.rows);
    if (r.rows <= l.h && r.cols + 6 <= ax0) r.copyTo(m(cv::Rect(6, y, r.cols, r.rows)));
  }
  const auto f = front(p);
  for (std::size_t i = 1; p.join_marked && i < f.size(); ++i) cv::line(m, pt(f[i - 1]->x, f[i - 1]->y), pt(f[i]->x, f[i]->y), cv::Scalar(51, 51, 51), 1, cv::LINE_AA);
  for (const auto& q : p.points) {
    cv::circle(m, pt(q.x, q.y), 4, bgr(colour(q.group)), cv::FILLED, cv::LINE_AA);
    if (q.marked) cv::circle(m, pt(q.x, q.y), 7, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (const Label& t : l.labels) {
    const cv::Point at(static_cast<int>(std::lround(t.x)), static_cast<int>(std::lround(t.y)));
    if (t.moved) {
      const int end = t.x < l.px(t.point->x) ? at.x + static_cast<int>(kLabelCharWidth * static_cast<double>(t.point->label.size())) : at.x;
      cv::line(m, pt(t.point->x, t.point->y), {end, at.y - 4}, cv::Scalar(136, 136, 136), 1, cv::LINE_AA);
    }
    text(t.point->label, at, 0.36);
  }
  int ly = static_cast<int>(l.top) + 10;
  for (std::size_t g = 0; g < p.groups.size(); ++g, ly += 20) {
    cv::circle(m, {ax1 + 20, ly}, 5, bgr(colour(g)), cv::FILLED, cv::LINE_AA);
    text(p.groups[g], {ax1 + 32, ly + 4}, 0.42);
  }
  cv::circle(m, {ax1 + 20, ly}, 7, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  text(p.marked_name, {ax1 + 32, ly + 4}, 0.42);
  io::write_image(png, m);
}

}  // namespace mcpl::viz
