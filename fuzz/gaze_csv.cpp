// A recording's CSV files: the first byte picks the reader (even: the gaze, frame,x,y; odd: the
// truth, frame,x,y,class,x0,y0,x1,y1), the rest is the file.
#include "harness.hpp"
#include "mcpl/gaze/gaze_file.hpp"

namespace mcpl::fuzz {
int gaze_csv(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool gaze = data[0] % 2 == 0;
  const auto file = write_input(gaze ? "gaze.csv" : "truth.csv", data + 1, size - 1);
  return guarded("gaze_csv", [&] {
    if (gaze) (void)gaze::read_gaze_csv(file);
    else (void)gaze::read_truth_csv(file);
  });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::gaze_csv)
