#pragma once
// A scatter plot for people: points in named groups (a colour each), some marked (ringed and
// joined by a line, as a Pareto front is drawn), some labelled; axes with ticks and names.
// Written as SVG (for the browser and docs) and drawn to a PNG (for a quick look), from the same
// layout so the two show the same thing. Used by `mcpl dse` (runtime against power, Fig. 12).
#include <string>
#include <vector>

namespace mcpl::viz {

struct ScatterPoint {
  double x = 0, y = 0;
  std::size_t group = 0;  // index into ScatterPlot::groups
  bool marked = false;    // ringed, and joined to the other marked points in x order
  std::string label;      // written beside the point when not empty
};

struct ScatterPlot {
  std::string title, x_label, y_label;
  std::vector<std::string> groups;  // legend entries, one colour each
  std::string marked_name = "Pareto front";
  bool join_marked = true;  // a line through the marked points in x order (a 2-D front); false: rings only
  bool log_x = false;       // a logarithmic x axis (every x must be > 0), for values spanning decades
  std::vector<ScatterPoint> points;
  int width = 900, height = 600;
};

// std::invalid_argument when a point is not finite, names a group that does not exist, or has
// x <= 0 on a logarithmic axis. Labels are placed so they do not overlap each other (a leader
// line joins a label moved away from its point).
std::string scatter_svg(const ScatterPlot& plot);
// Throws std::runtime_error naming the file when it cannot be written.
void write_scatter_png(const ScatterPlot& plot, const std::string& png);

}  // namespace mcpl::viz
