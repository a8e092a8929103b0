// A recording's CSV files: the gaze track and the truth (mcpl/gaze/gaze_file.hpp).
#include "mcpl/gaze/gaze_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace mcpl::gaze {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream in(line);
  while (std::getline(in, f, ',')) out.push_back(trim(f));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

GazeTrack read_gaze_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw GazeFileError(file.string() + ": cannot open the gaze file");
  const auto where = [&](std::size_t line) { return file.string() + ":" + std::to_string(line) + ": "; };
  std::string line;
  std::size_t n = 0;
  bool header = false;
  GazeTrack t;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line = line.substr(3);  // a byte-order mark
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = fields(line);
    if (!header) {
      if (f.size() != 3 || f[0] != "frame" || f[1] != "x" || f[2] != "y")
        throw GazeFileError(where(n) + "the header must be 'frame,x,y', not '" + trim(line) + "'");
      header = true;
      continue;
    }
    if (f.size() != 3) throw GazeFileError(where(n) + "expected 3 fields (frame,x,y), found " + std::to_string(f.size()) + ": '" + trim(line) + "'");
    char* end = nullptr;
    errno = 0;
    const long frame = std::strtol(f[0].c_str(), &end, 10);
    if (f[0].empty() || *end != '\0' || errno == ERANGE) throw GazeFileError(where(n) + "frame '" + f[0] + "' is not a whole number");
    if (frame < 0) throw GazeFileError(where(n) + "frame " + f[0] + " is negative");
    double xy[2];
    for (int k = 0; k < 2; ++k) {
      const std::string& s = f[1 + k];
      errno = 0;
      xy[k] = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(xy[k]))
        throw GazeFileError(where(n) + (k == 0 ? "x" : "y") + " '" + s + "' is not a finite number");
    }
    ++t.rows;
    auto it = t.frames.find(frame);
    if (it == t.frames.end()) {
      t.frames[frame] = Fixation{xy[0], xy[1], 1};
    } else {  // the running mean of the frame's samples
      Fixation& g = it->second;
      ++g.samples;
      g.x += (xy[0] - g.x) / g.samples;
      g.y += (xy[1] - g.y) / g.samples;
    }
  }
  if (!header) throw GazeFileError(file.string() + ": empty: a gaze file starts with the header 'frame,x,y'");
  return t;
}

std::map<long, TruthRow> read_truth_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw GazeFileError(file.string() + ": cannot open the truth file");
  std::string line;
  std::size_t n = 0;
  std::map<long, TruthRow> t;
  const auto where = [&] { return file.string() + ":" + std::to_string(n) + ": "; };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (n == 1) {
      if (line != "frame,x,y,class,x0,y0,x1,y1") throw GazeFileError(where() + "the header must be 'frame,x,y,class,x0,y0,x1,y1'");
      continue;
    }
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string v;
    while (std::getline(s, v, ',')) f.push_back(v);
    if (f.size() != 8) throw GazeFileError(where() + "expected 8 fields, found " + std::to_string(f.size()));
    char* end = nullptr;
    errno = 0;
    const long frame = std::strtol(f[0].c_str(), &end, 10);
    if (f[0].empty() || *end || frame < 0 || errno == ERANGE) throw GazeFileError(where() + "frame '" + f[0] + "' is not a whole number >= 0");
    double num[6];
    const int at[6] = {1, 2, 4, 5, 6, 7};
    for (int k = 0; k < 6; ++k) {
      const std::string& x = f[static_cast<std::size_t>(at[k])];
      num[k] = std::strtod(x.c_str(), &end);
      if (x.empty() || *end || !std::isfinite(num[k])) throw GazeFileError(where() + "'" + x + "' is not a finite number");
    }
    t[frame] = TruthRow{num[0], num[1], f[3], num[2], num[3], num[4], num[5]};
  }
  if (n == 0) throw GazeFileError(file.string() + ": empty: a truth file starts with its header");
  return t;
}

std::optional<Fixation> fixation_at(GazeTrack& track, long frame, int width, int height) {
  const auto it = track.frames.find(frame);
  if (it == track.frames.end()) return std::nullopt;
  const Fixation& g = it->second;
  if (g.x < 0 || g.y < 0 || g.x > width - 1 || g.y > height - 1) {
    ++track.outside;
    return std::nullopt;
  }
  return g;
}

}  // namespace mcpl::gaze
