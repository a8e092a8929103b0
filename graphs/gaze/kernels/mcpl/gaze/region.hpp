#pragma once
// The gaze pipeline's noise reduction and box generation as one source for the CPU graph and
// the lowered HLS region (mcpl lower --graph gaze, docs/gaze.md "To the FPGA").
//
//   reduce_noise  a frame's aligned gaze points -> the points kept by the outlier clustering and
//                 the KDE peak of those (gaze_clusters.hpp, kde.hpp)
//   propose       the estimate -> the 300 x 300 crop and the 9 boxes (proposals.hpp)
//
// The CPU graph's noise_reduction and proposals processes call these two functions in the
// pipeline's number type (double, float or the fixed-point format); the region's processes
// (below) call the same functions between hls::streams, so a C simulation of the region gives the
// CPU run's bits. C++14, no allocation, no exceptions, loops bounded by kMaxPoints and kMaxR.
#include <stdint.h>
#include <string.h>

#include "mcpl/numeric/traits.hpp"
#include "mcpl/vision/gaze_clusters.hpp"
#include "mcpl/vision/kde.hpp"
#include "mcpl/vision/proposals.hpp"

namespace mcpl {
namespace gaze {
namespace hls_region {

using vision::GazePoint;
using vision::PixelBox;

// The newest kMaxPoints aligned points are the KDE's (10 frames at 25 fps, with room for more);
// kMaxR bounds the KDE's search radius (kde.hpp), enough for h up to about 10 px.
enum { kMaxPoints = 16, kMaxR = 24, kProposals = vision::kProposals };

// The host's configuration (s_axilite), the same for every frame of a run.
template <class T>
struct Config {
  T bandwidth;       // the KDE's h, px
  T cluster_radius;  // the outlier clustering's link radius, px
  int32_t reject;    // 1: cluster and keep the main cluster before the KDE
  int32_t width, height;  // the frame's
};

// A frame's aligned gaze points, oldest first (the input memory's element).
template <class T>
struct Points {
  int32_t count;
  GazePoint<T> p[kMaxPoints];
};

// noise_reduction -> proposals: the estimate and which points it used.
template <class T>
struct Estimate {
  int32_t found;     // 0: no point left in the frame, no estimate
  int32_t exact;     // 0: h too wide for kMaxR, the peak is not proven (the CPU searches the box)
  int32_t x, y;      // the peak's pixel
  int32_t used;      // points the KDE used
  int32_t rejected;  // points the clustering dropped (of those inside the frame)
  T density;         // the peak's density (the sum of the kept points' kernels)
  uint8_t kept[kMaxPoints];     // per input point: 1 used by the KDE
  uint8_t outside[kMaxPoints];  // per input point: 1 off the frame (carried out by the alignment)
};

// proposals -> the output memory: the crop and the boxes in the crop's pixels.
struct Proposals {
  int32_t found;  // 0: no estimate, no crop
  PixelBox crop;
  PixelBox boxes[kProposals];
};

// The output memory's element: what the CPU's two processes give the rest of the graph.
template <class T>
struct Result {
  Estimate<T> estimate;
  Proposals proposals;
};

// ---- The two kernels ------------------------------------------------------------------------

// The points off the frame are left out (the alignment can carry old points out of it), then the
// clustering (when c.reject) and the KDE peak of what is kept.
template <class T>
Estimate<T> reduce_noise(const Config<T>& c, const Points<T>& in) {
  Estimate<T> e;
  e.found = 0;
  e.exact = 1;
  e.x = e.y = -1;
  e.used = e.rejected = 0;
  e.density = T(0);
  const int n_in = in.count < 0 ? 0 : (in.count > kMaxPoints ? static_cast<int>(kMaxPoints) : in.count);
  const T last_x = numeric::from_int<T>(c.width - 1), last_y = numeric::from_int<T>(c.height - 1);
  GazePoint<T> inside[kMaxPoints];
  int index[kMaxPoints];  // inside[k] is in.p[index[k]]
  int n = 0;
  for (int i = 0; i < kMaxPoints; ++i) {
    e.kept[i] = 0;
    e.outside[i] = 0;
    inside[i].x = inside[i].y = T(0);
    index[i] = 0;
    if (i >= n_in) continue;
    const GazePoint<T>& p = in.p[i];
    if (p.x < T(0) || p.y < T(0) || p.x > last_x || p.y > last_y) {
      e.outside[i] = 1;
      continue;
    }
    inside[n] = p;
    index[n] = i;
    ++n;
  }
  uint8_t keep[kMaxPoints];
  for (int i = 0; i < kMaxPoints; ++i) keep[i] = 1;
  if (c.reject && n > 0) vision::keep_main_cluster<T, kMaxPoints>(inside, n, c.cluster_radius, keep);
  GazePoint<T> used[kMaxPoints];
  int m = 0;
  for (int k = 0; k < kMaxPoints; ++k) {
    used[k].x = used[k].y = T(0);
    if (k >= n) continue;
    if (keep[k]) {
      used[m++] = inside[k];
      e.kept[index[k]] = 1;
    }
  }
  e.used = m;
  e.rejected = n - m;
  if (m == 0) return e;
  const vision::KdePeak<T> pk = vision::kde_peak<T, kMaxPoints, kMaxR>(used, m, c.bandwidth, c.width, c.height);
  e.exact = pk.exact ? 1 : 0;
  e.found = pk.found && pk.exact ? 1 : 0;
  e.x = pk.x;
  e.y = pk.y;
  e.density = pk.density;
  return e;
}

template <class T>
Proposals propose(const Config<T>& c, const Estimate<T>& e) {
  Proposals p;
  p.found = e.found;
  p.crop.x0 = p.crop.y0 = p.crop.x1 = p.crop.y1 = 0;
  for (int i = 0; i < kProposals; ++i) p.boxes[i] = p.crop;
  if (!e.found) return p;
  p.crop = vision::crop_around(e.x, e.y, c.width, c.height);
  vision::proposals_around(e.x, e.y, p.crop, p.boxes);
  return p;
}

// ---- The region's processes (hls::stream from hls_stream.h, included before this header) -----

#ifdef MCPL_GAZE_REGION_PROCESSES
// The input memory to the points' stream: the count, then kMaxPoints points (the unused zero),
// so that every call moves the same number of tokens (static rates).
template <class T>
void read_points(const Points<T> points[1], hls::stream<int32_t>& count, hls::stream<GazePoint<T> >& pts) {
  count.write(points[0].count);
  for (int i = 0; i < kMaxPoints; ++i) {
#pragma HLS PIPELINE II = 1
    pts.write(points[0].p[i]);
  }
}

template <class T>
void noise_reduction(const Config<T> config, hls::stream<int32_t>& count, hls::stream<GazePoint<T> >& pts, hls::stream<Estimate<T> >& estimate) {
  Points<T> in;
  in.count = count.read();
  for (int i = 0; i < kMaxPoints; ++i) {
#pragma HLS PIPELINE II = 1
    in.p[i] = pts.read();
  }
  estimate.write(reduce_noise(config, in));
}

// The estimate rides along with the boxes to the output, as the CPU token carries both on.
template <class T>
void proposals(const Config<T> config, hls::stream<Estimate<T> >& estimate, hls::stream<Estimate<T> >& estimate_out, hls::stream<Proposals>& boxes) {
  const Estimate<T> e = estimate.read();
  boxes.write(propose(config, e));
  estimate_out.write(e);
}

template <class T>
void write_result(hls::stream<Estimate<T> >& estimate, hls::stream<Proposals>& boxes, Result<T> result[1]) {
  result[0].estimate = estimate.read();
  result[0].proposals = boxes.read();
}
#endif

// ---- Conversions between the recording's doubles and the design's numbers -------------------
// For the host and the testbench, not the region: every byte of the result is set (padding
// zeroed), so that a recording compares bit for bit.

template <class To, class From>
inline To converted_number(const From& v) {
  return numeric::lit<To>(numeric::to_double(v));
}
template <class To, class From>
inline Config<To> converted(const Config<From>& c) {
  Config<To> o;
  memset(static_cast<void*>(&o), 0, sizeof o);
  o.bandwidth = converted_number<To>(c.bandwidth);
  o.cluster_radius = converted_number<To>(c.cluster_radius);
  o.reject = c.reject;
  o.width = c.width;
  o.height = c.height;
  return o;
}
template <class To, class From>
inline Points<To> converted(const Points<From>& in) {
  Points<To> o;
  memset(static_cast<void*>(&o), 0, sizeof o);
  o.count = in.count;
  for (int i = 0; i < kMaxPoints; ++i) {
    o.p[i].x = converted_number<To>(in.p[i].x);
    o.p[i].y = converted_number<To>(in.p[i].y);
  }
  return o;
}
template <class To, class From>
inline Result<To> converted(const Result<From>& r) {
  Result<To> o;
  memset(static_cast<void*>(&o), 0, sizeof o);
  o.estimate.found = r.estimate.found;
  o.estimate.exact = r.estimate.exact;
  o.estimate.x = r.estimate.x;
  o.estimate.y = r.estimate.y;
  o.estimate.used = r.estimate.used;
  o.estimate.rejected = r.estimate.rejected;
  o.estimate.density = converted_number<To>(r.estimate.density);
  for (int i = 0; i < kMaxPoints; ++i) {
    o.estimate.kept[i] = r.estimate.kept[i];
    o.estimate.outside[i] = r.estimate.outside[i];
  }
  o.proposals = r.proposals;
  return o;
}

}  // namespace hls_region
}  // namespace gaze
}  // namespace mcpl
