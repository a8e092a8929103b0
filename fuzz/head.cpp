// A recognition weights file (`mcpl gaze train`'s: a magic line, a JSON header, float arrays).
#include "harness.hpp"
#include "mcpl/dnn/recognition_head.hpp"

namespace mcpl::fuzz {
int head(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input("head.bin", data, size);
  return guarded("head", [&] { (void)dnn::load_head(file); });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::head)
