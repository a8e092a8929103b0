#include "mcpl/hw/device.hpp"

#include <cstdio>

namespace mcpl::hw {

Device xczu9eg() { return Device{"xczu9eg-ffvb1156-2-e", Resources{2520, 1824, 274080, 548160}, 200}; }

std::string Overflow::message() const {
  char b[160];
  std::snprintf(b, sizeof b, "%s: %.0f used, %.0f available (%.0f over, %.0f %%)", resource.c_str(), used, available, used - available,
                100.0 * used / available);
  return b;
}

std::vector<Overflow> overflows(const Resources& used, const Device& d) {
  std::vector<Overflow> out;
  const auto check = [&out](const char* name, double u, double a) {
    if (u > a) out.push_back({name, u, a});
  };
  check("DSP", used.dsp, d.capacity.dsp);
  check("BRAM18", used.bram18, d.capacity.bram18);
  check("LUT", used.lut, d.capacity.lut);
  check("FF", used.ff, d.capacity.ff);
  return out;
}

}  // namespace mcpl::hw
