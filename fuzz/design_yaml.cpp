// synth.yaml and runtime.yaml: the first byte picks which reader, the rest is the file.
#include "harness.hpp"
#include "mcpl/pose/config.hpp"

namespace mcpl::fuzz {
int design_yaml(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool synth = data[0] % 2 == 0;
  const auto file = write_input(synth ? "synth.yaml" : "runtime.yaml", data + 1, size - 1);
  return guarded("design_yaml", [&] {
    if (synth) (void)pose::read_synth(file);
    else (void)pose::read_runtime(file);
  });
}
}  // namespace mcpl::fuzz
MCPL_FUZZ_TARGET(mcpl::fuzz::design_yaml)
