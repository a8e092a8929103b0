#pragma once
// What the common operators of a kernel cost on an UltraScale+ device: the arithmetic a
// resource estimate is built from. Sources: the DSP48E2's 27 x 18 multiplier (UG579), BRAM18's
// aspect ratios (UG573: 16K x 1 ... 1K x 18, 512 x 36), SRL32 shift registers for shallow FIFOs
// (UG574); the LUT and FF counts of adders, comparators and floating-point cores are estimates
// (a LUT and a FF per bit of a pipelined adder; Vitis's single-precision cores, as their
// characterisation reports them in order of magnitude), stated as such in docs/hardware-model.md.
#include <algorithm>
#include <cmath>

#include "mcpl/hw/device.hpp"

namespace mcpl::hw {

// An a x b bit multiply: ceil(a/27) x ceil(b/18) DSP48E2, the wider operand on the 27-bit port;
// plus the adders that join the partial products when it takes more than one.
inline Resources multiply(int a_bits, int b_bits) {
  const int a = std::max(a_bits, b_bits), b = std::min(a_bits, b_bits);
  const double dsp = std::ceil(a / 27.0) * std::ceil(b / 18.0);
  const double join = (dsp - 1) * (a + b);  // an adder of the product's width per extra slice, roughly
  return Resources{dsp, 0, join, static_cast<double>(a + b)};
}

// A pipelined adder, subtractor or comparator of w bits: a LUT and a FF per bit.
inline Resources add(int w) { return Resources{0, 0, static_cast<double>(w), static_cast<double>(w)}; }

// A pipelined divider of w bits (radix 2, one stage per bit): about w LUTs and w FFs per stage.
inline Resources divide(int w) { return Resources{0, 0, static_cast<double>(w) * w, static_cast<double>(w) * w}; }

// Single-precision floating point (estimates): add 2 DSP, multiply 3 DSP, exp 7 DSP.
inline Resources float_add() { return Resources{2, 0, 220, 300}; }
inline Resources float_multiply() { return Resources{3, 0, 120, 150}; }
inline Resources float_exp() { return Resources{7, 0, 900, 1000}; }

// A memory of `words` words of `width` bits in BRAM18: the better of the 1K x 18 and 512 x 36
// shapes (and 2K x 9 ... 16K x 1 for narrow words); a memory of 0 words takes none.
inline double bram18(long words, int width) {
  if (words <= 0 || width <= 0) return 0;
  double best = 1e300;
  for (const auto& [depth, w] : {std::pair<long, int>{16384, 1}, {8192, 2}, {4096, 4}, {2048, 9}, {1024, 18}, {512, 36}})
    best = std::min(best, std::ceil(static_cast<double>(words) / depth) * std::ceil(static_cast<double>(width) / w));
  return best;
}

// A FIFO of `depth` tokens of `width` bits: shift registers (SRL32, a LUT per bit per 32 slots)
// up to 512 bits of storage, BRAM beyond, plus its pointers and flags.
inline Resources fifo(long depth, int width) {
  const double bits = static_cast<double>(depth) * width;
  if (bits <= 512 || depth <= 32) return Resources{0, 0, std::ceil(depth / 32.0) * width + 10, static_cast<double>(width) + 10};
  return Resources{0, bram18(depth, width), 30, 40};
}

}  // namespace mcpl::hw
