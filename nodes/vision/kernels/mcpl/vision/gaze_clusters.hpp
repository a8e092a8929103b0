#pragma once
// Outlier rejection before the KDE (what the second seed paper leaves for future work, Section
// 3.3: "a simple clustering algorithm to find the outlier gaze fixation points and discard
// them"). The aligned points are linked when closer than a radius; the linked groups are
// clusters (single linkage); the largest cluster is kept, and of clusters equally large the one
// with the newest point (the wearer's gaze now), so one saccade to a distractor cannot pull the
// estimate however far it lands.
//
// HLS-valid like kde.hpp: C++14, no allocation, loops bounded by MaxPoints.
#include <stdint.h>

#include "mcpl/vision/kde.hpp"

namespace mcpl {
namespace vision {

// keep[i] = 1 for the points of the kept cluster, 0 for the rejected; returns how many are kept.
// The points are in time order, newest last.
template <class T, int MaxPoints>
int keep_main_cluster(const GazePoint<T> pts[], int n, const T& radius, uint8_t keep[]) {
  n = n < MaxPoints ? n : MaxPoints;
  if (n <= 0) return 0;
  // Labels by repeated relaxation: each point takes the smallest label of a linked point. At
  // most n rounds settle a chain of n points.
  int label[MaxPoints];
  for (int i = 0; i < MaxPoints; ++i) label[i] = i;
  const T r2 = T(radius * radius);
  for (int round = 0; round < MaxPoints; ++round) {
    if (round >= n) break;
    bool changed = false;
    for (int i = 0; i < MaxPoints; ++i) {
      if (i >= n) break;
      for (int j = 0; j < MaxPoints; ++j) {
        if (j >= n) break;
        const T dx = T(pts[i].x - pts[j].x), dy = T(pts[i].y - pts[j].y);
        // |dx|, |dy| > radius cannot link; testing them first keeps the square in range.
        const bool near = numeric::abs(dx) <= radius && numeric::abs(dy) <= radius && T(T(dx * dx) + T(dy * dy)) <= r2;
        if (near && label[j] < label[i]) {
          label[i] = label[j];
          changed = true;
        }
      }
    }
    if (!changed) break;
  }
  // The largest cluster; ties to the one holding the newest point.
  int best = -1, best_size = 0, best_newest = -1;
  for (int c = 0; c < MaxPoints; ++c) {
    if (c >= n) break;
    int size = 0, newest = -1;
    for (int i = 0; i < MaxPoints; ++i) {
      if (i >= n) break;
      if (label[i] == c) {
        ++size;
        newest = i;
      }
    }
    if (size > best_size || (size == best_size && size > 0 && newest > best_newest)) {
      best = c;
      best_size = size;
      best_newest = newest;
    }
  }
  for (int i = 0; i < MaxPoints; ++i) {
    if (i >= n) break;
    keep[i] = label[i] == best ? 1 : 0;
  }
  return best_size;
}

}  // namespace vision
}  // namespace mcpl
