#pragma once
// The FPGA a design must fit: its resources, its clock, and how a design's use of them is
// checked. Nothing here knows what the design computes.
#include <string>
#include <vector>

namespace mcpl::hw {

struct Resources {
  double dsp = 0, bram18 = 0, lut = 0, ff = 0;
  Resources& operator+=(const Resources& o) {
    dsp += o.dsp;
    bram18 += o.bram18;
    lut += o.lut;
    ff += o.ff;
    return *this;
  }
  friend Resources operator+(Resources a, const Resources& b) { return a += b; }
  friend Resources operator*(double k, Resources a) {
    a.dsp *= k;
    a.bram18 *= k;
    a.lut *= k;
    a.ff *= k;
    return a;
  }
};

struct Device {
  std::string name;  // the part, as Vitis names it
  Resources capacity;
  double clock_mhz = 200;
};

// The ZCU102's XCZU9EG (xczu9eg-ffvb1156-2-e): 2520 DSP48E2, 912 BRAM36 = 1824 BRAM18,
// 274,080 LUT, 548,160 FF (the device's product table), at the first paper's 200 MHz.
Device xczu9eg();

// A resource a design uses more of than the device has: which, how much, and by how much over.
struct Overflow {
  std::string resource;  // "DSP", "BRAM18", "LUT", "FF"
  double used = 0, available = 0;
  std::string message() const;  // "BRAM18: 2100 used, 1824 available (276 over, 115 %)"
};
std::vector<Overflow> overflows(const Resources& used, const Device& d);

}  // namespace mcpl::hw
