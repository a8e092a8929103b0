#include "mcpl/output.hpp"

#include "mcpl/io/atomic_file.hpp"

#include <opencv2/imgcodecs.hpp>

#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace mcpl::cli {

namespace fs = std::filesystem;

void make_out_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw std::runtime_error("--out '" + dir + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the folder '" + dir + "': " + ec.message());
}

pose::Progress iteration_progress(const pose::Problem& p, bool quiet) {
  if (quiet) return {};
  const std::string algo = pose::to_string(p.design.synth.algorithm);
  const int iterations = p.iterations();
  return [algo, iterations](int it, double ms, const std::vector<pose::Particle>&) {
    std::fprintf(stderr, "mcpl: %s iteration %d/%d  %.1f ms\n", algo.c_str(), it, iterations, ms);
  };
}

// Both through a temporary renamed when complete (mcpl/io/atomic_file.hpp): a failed or
// interrupted write never leaves a truncated file that looks whole.
void write_image(const std::string& path, const cv::Mat& image) { io::write_image(path, image); }

void write_file(const std::string& path, const std::string& text) { io::write_file(path, text); }

namespace {
std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}
}  // namespace

bool render_svg(const std::string& dot_path, const std::string& svg_path) {
  if (std::system("command -v dot >/dev/null 2>&1") != 0) {
    std::cerr << "mcpl: note: Graphviz 'dot' is not installed; wrote " << dot_path << " but no SVG\n";
    return false;
  }
  // Graphviz writes a temporary, renamed when it has finished (as io::write_file does).
  const fs::path tmp = io::temporary_for(svg_path);
  if (fs::path(svg_path).has_parent_path()) fs::create_directories(fs::path(svg_path).parent_path());
  const std::string cmd = "dot -Tsvg " + shell_quote(dot_path) + " -o " + shell_quote(tmp.string());
  std::error_code ec;
  if (std::system(cmd.c_str()) != 0) {
    fs::remove(tmp, ec);
    throw std::runtime_error("Graphviz failed to render '" + dot_path + "'");
  }
  fs::rename(tmp, svg_path, ec);
  if (ec) throw std::runtime_error(svg_path + ": cannot write it: " + ec.message());
  return true;
}

double process_cpu_ns() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1e9 * static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e3 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void write_artefacts(const RunResult& r, const std::string& profile_json, const std::string& trace_json, const std::string& dot,
                     const std::string& svg, bool full_graph) {
  if (!profile_json.empty()) {
    write_file(profile_json, r.profile.to_json());
    std::cerr << "mcpl: profile written to " << profile_json << "\n";
  }
  if (!trace_json.empty() && r.trace) {
    std::ostringstream os;
    r.trace->write_chrome(os);
    write_file(trace_json, os.str());
    std::cerr << "mcpl: trace written to " << trace_json << " (open it in https://ui.perfetto.dev or chrome://tracing)\n";
    if (r.trace->truncated)
      std::cerr << "mcpl: note: the trace reached its cap of " << r.trace->cap
                << " events and stops there; raise it with --trace-cap\n";
  }
  std::string dot_path = dot;
  if (dot_path.empty() && !svg.empty()) dot_path = svg + ".dot";
  if (!dot_path.empty()) {
    write_file(dot_path, r.profile.to_dot(full_graph));
    if (!dot.empty()) std::cerr << "mcpl: graph written to " << dot_path << "\n";
  }
  if (!svg.empty() && render_svg(dot_path, svg)) std::cerr << "mcpl: graph picture written to " << svg << "\n";
}

void write_profile_folder(const std::string& dir, const std::string& text, const ProfileReport& report, const RunResult& r, bool full_graph,
                          bool quiet) {
  const std::filesystem::path d(dir);
  write_file((d / "report.txt").string(), text);
  write_file((d / "report.json").string(), report.to_json());
  write_file((d / "profile.json").string(), r.profile.to_json());
  if (r.trace) {
    std::ostringstream os;
    r.trace->write_chrome(os);
    write_file((d / "trace.json").string(), os.str());
    write_file((d / "occupancy.svg").string(), occupancy_svg(r.profile, *r.trace));
    if (r.trace->truncated)
      std::cerr << "mcpl: note: the trace reached its cap of " << r.trace->cap << " events and stops there; raise it with --trace-cap\n";
  }
  write_file((d / "graph.dot").string(), r.profile.to_dot(full_graph));
  const bool svg = render_svg((d / "graph.dot").string(), (d / "graph.svg").string());
  std::cout << text;
  if (!quiet)
    std::cerr << "mcpl: wrote " << (d / "report.txt").string() << ", report.json, profile.json" << (r.trace ? ", trace.json (open it in https://ui.perfetto.dev)" : "")
              << ", graph.dot" << (svg ? ", graph.svg" : "") << (r.trace ? ", occupancy.svg" : "") << "\n";
}

}  // namespace mcpl::cli
