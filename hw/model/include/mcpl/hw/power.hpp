#pragma once
// Power of a design on the device: a static part and a dynamic part that grows with the
// resources it uses and the clock. The dynamic part weighs each resource by its relative
// switching power (a DSP48E2 slice and a BRAM18 block a hundred LUTs' worth each, a FF a third of
// a LUT: an assumption, stated in docs/hardware-model.md) and scales one coefficient, fitted with
// the static part to the first paper's measured designs (bench/hw_calibration).
#include "mcpl/hw/device.hpp"

namespace mcpl::hw {

struct PowerModel {
  // Fitted (bench/hw_calibration, 2026-12-18). The line through the paper's two designs would put
  // the static part below zero (our resource estimates of the two differ by 12 %, their measured
  // power by 52 %), so the static part is held at zero and the coefficient is the least-squares
  // one: NBP 4.15 W (paper 4.7), the rigid filter 3.71 W (paper 3.1). docs/hardware-model.md.
  double static_w = 0;
  double dynamic_w_per_unit = 9.80e-6;  // watts per weighted resource unit at 200 MHz
  double dsp_weight = 100, bram18_weight = 100, lut_weight = 1, ff_weight = 0.33;
  double reference_mhz = 200;

  // Weighted resource units.
  double units(const Resources& r) const { return dsp_weight * r.dsp + bram18_weight * r.bram18 + lut_weight * r.lut + ff_weight * r.ff; }
  double dynamic_w(const Resources& r, double clock_mhz) const { return dynamic_w_per_unit * units(r) * clock_mhz / reference_mhz; }
  double watts(const Resources& r, double clock_mhz) const { return static_w + dynamic_w(r, clock_mhz); }
};

}  // namespace mcpl::hw
