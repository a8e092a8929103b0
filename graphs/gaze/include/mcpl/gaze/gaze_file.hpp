#pragma once
// A recording's CSV files: the gaze and the truth. The wearer's gaze is a CSV file with the
// header `frame,x,y` (the video frame's index from 0, and the fixation in that frame's pixels).
// A frame with no row has no fixation; a frame with several rows (an eye tracker faster than
// the camera) gets their mean. A fixation outside the frame is no fixation, and is counted
// (GazeTrack::outside).
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace mcpl::gaze {

// A gaze file that cannot be read: the message names the file and the line.
class GazeFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Fixation {
  double x = 0, y = 0;
  int samples = 1;  // rows averaged into it
};

struct GazeTrack {
  std::map<long, Fixation> frames;  // by frame index
  std::size_t rows = 0;             // data rows read
  std::size_t outside = 0;          // rows (of frames) found outside the frame by fixation_at
  long last_frame() const { return frames.empty() ? -1 : frames.rbegin()->first; }
};

// Reads a gaze file. Throws GazeFileError naming the file and line: a missing file, a header
// other than frame,x,y, a row without three fields, a frame index that is not a whole number or
// is negative, an x or y that is not a finite number.
GazeTrack read_gaze_csv(const std::filesystem::path& file);

// The fixation of frame `frame` of a width x height video, or none (no row, or outside the
// frame: counted in track.outside once per frame).
std::optional<Fixation> fixation_at(GazeTrack& track, long frame, int width, int height);

// A recording's truth (for `mcpl gaze eval`): the gaze target and its object, per frame.
struct TruthRow {
  double x = 0, y = 0;  // the true gaze target
  std::string cls;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the target's box
};

// truth.csv: `frame,x,y,class,x0,y0,x1,y1`. Throws GazeFileError naming the file and line.
std::map<long, TruthRow> read_truth_csv(const std::filesystem::path& file);

}  // namespace mcpl::gaze
