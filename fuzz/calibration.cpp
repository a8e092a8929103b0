// A calibration file (CMU Panoptic's or the seed's JSON), read as `mcpl hpe` reads it (HD cameras
// only) and with every camera type kept.
#include "harness.hpp"
#include "mcpl/multiview/calibration.hpp"

namespace mcpl::fuzz {
int calibration(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input("calibration.json", data, size);
  guarded("calibration", [&] { (void)multiview::read_calibration(file); });
  multiview::CalibrationOptions all;
  all.type = "";
  return guarded("calibration", [&] { (void)multiview::read_calibration(file, all); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::calibration)
