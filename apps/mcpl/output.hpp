#pragma once
// Writing run artefacts: the profile (JSON), the Chrome trace, the Graphviz file and its SVG.
#include <string>

#include <opencv2/core.hpp>

#include "mcpl/pose/estimator.hpp"
#include "mcpl/runtime.hpp"

namespace mcpl::cli {

// Makes the --out folder of a command (and its parents); throws naming it if it is a file or
// cannot be made.
void make_out_dir(const std::string& dir);
// The progress line per iteration ("mcpl: nbp iteration 3/10  112.4 ms") on stderr; nothing
// when quiet.
pose::Progress iteration_progress(const pose::Problem& p, bool quiet);
// Writes text to a file (through a temporary name, renamed when whole), creating parent
// folders; throws with the path on failure.
void write_file(const std::string& path, const std::string& text);
// Writes a picture (PNG, JPEG: by the extension) the same way.
void write_image(const std::string& path, const cv::Mat& image);
// Renders a .dot file to SVG with Graphviz's dot; returns false (and says why on stderr) if
// Graphviz is not installed.
bool render_svg(const std::string& dot_path, const std::string& svg_path);
// CPU time of this program so far (every thread, user and system), in nanoseconds.
double process_cpu_ns();
// Writes what was asked for; the paths may be empty.
void write_artefacts(const RunResult& r, const std::string& profile_json, const std::string& trace_json, const std::string& dot,
                     const std::string& svg, bool full_graph = false);
// The folder of mcpl profile and mcpl gaze profile: report.txt (the text, also on stdout),
// report.json, profile.json, trace.json and occupancy.svg (when traced), graph.dot and .svg;
// unless quiet, the files written on stderr.
void write_profile_folder(const std::string& dir, const std::string& text, const ProfileReport& report, const RunResult& r, bool full_graph,
                          bool quiet);

}  // namespace mcpl::cli
