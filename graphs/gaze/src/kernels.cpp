// The gaze region's kernels on the CPU, in the run's number type (kernels.hpp).
#include "mcpl/gaze/kernels.hpp"

#include <sstream>
#include <stdexcept>

namespace mcpl::gaze {

namespace hr = hls_region;

KernelNumeric parse_kernel_numeric(const std::string& s) {
  if (s == "double") return KernelNumeric::double_;
  if (s == "float") return KernelNumeric::float_;
  if (s == "fixed") return KernelNumeric::fixed;
  throw std::invalid_argument("numeric '" + s + "': one of double, float, fixed (" + kde_fixed_format() + ")");
}

std::string to_string(KernelNumeric n) {
  switch (n) {
    case KernelNumeric::double_: return "double";
    case KernelNumeric::float_: return "float";
    case KernelNumeric::fixed: return "fixed";
  }
  return "";
}

const char* kde_fixed_format() { return "ap_fixed<32,13>"; }

std::string kernel_problem(KernelNumeric n, double bandwidth_px, double cluster_radius_px, int width, int height) {
  if (n != KernelNumeric::fixed) return "";
  const std::string f = kde_fixed_format();
  const int side = width > height ? width : height;
  std::ostringstream os;
  if (side > 4095) os << "a frame of " << width << " x " << height << " px is beyond " << f << " (sides up to 4095 px)";
  else if (bandwidth_px * 4096.0 <= side)
    os << "a bandwidth of " << bandwidth_px << " px is too small for " << f << " on a frame " << side << " px wide (an offset over h would overflow; more than "
       << side / 4096.0 << " px)";
  else if (cluster_radius_px >= 64) os << "a cluster radius of " << cluster_radius_px << " px is beyond " << f << " (its square overflows; under 64 px)";
  return os.str();
}

namespace {

// Calls f with a value of the number type of `n`.
template <class F>
auto in_numeric(KernelNumeric n, F&& f) {
  switch (n) {
    case KernelNumeric::float_: return f(float{});
    case KernelNumeric::fixed: return f(KdeFixed{});
    case KernelNumeric::double_: break;
  }
  return f(double{});
}

}  // namespace

Config<double> kernel_config(KernelNumeric n, double bandwidth_px, double cluster_radius_px, bool reject, int width, int height) {
  Config<double> c = zeroed<Config<double>>();
  c.bandwidth = bandwidth_px;
  c.cluster_radius = cluster_radius_px;
  c.reject = reject ? 1 : 0;
  c.width = width;
  c.height = height;
  return in_numeric(n, [&](auto t) { return hr::converted<double>(hr::converted<decltype(t)>(c)); });
}

Points<double> quantised(KernelNumeric n, const Points<double>& in) {
  return in_numeric(n, [&](auto t) { return hr::converted<double>(hr::converted<decltype(t)>(in)); });
}

Estimate<double> run_reduce_noise(KernelNumeric n, const Config<double>& c, const Points<double>& in) {
  return in_numeric(n, [&](auto t) {
    using T = decltype(t);
    Result<T> r = zeroed<Result<T>>();
    r.estimate = hr::reduce_noise(hr::converted<T>(c), hr::converted<T>(in));
    return hr::converted<double>(r).estimate;
  });
}

Proposals run_propose(KernelNumeric n, const Config<double>& c, const Estimate<double>& e) {
  return in_numeric(n, [&](auto t) {
    using T = decltype(t);
    Result<double> back = zeroed<Result<double>>();
    back.estimate = e;
    const Result<T> r = hr::converted<T>(back);
    return hr::propose(hr::converted<T>(c), r.estimate);
  });
}

}  // namespace mcpl::gaze
