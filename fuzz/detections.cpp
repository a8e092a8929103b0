// A recorded detection file (one camera's people in one frame, JSON) against a calibration of two
// cameras: 00_00 with its resolution (640 x 480), 00_01 without.
#include <string>

#include "harness.hpp"
#include "mcpl/hpe/detections.hpp"

namespace mcpl::fuzz {
int detections(const std::uint8_t* data, std::size_t size) {
  static const std::vector<multiview::Camera> cameras = [] {
    multiview::Camera a, b;
    a.name = "00_00";
    a.K << 600, 0, 320, 0, 600, 240, 0, 0, 1;
    a.width = 640;
    a.height = 480;
    b = a;
    b.name = "00_01";
    b.width = b.height = 0;
    return std::vector<multiview::Camera>{a, b};
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::size_t dropped = 0;
  return guarded("detections", [&] { (void)hpe::parse_detection(text, "00_00_000012.json", cameras, dropped); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::detections)
