#pragma once
// The crop and the object proposals around the gaze estimate (the second seed paper, Section
// 2.4): a 300 x 300 crop centred on the estimate and moved inside the frame, and 9 boxes
// centred on the estimate, of 3 scales and 3 aspect ratios (width : height = 1:2, 1:1, 2:1),
// every side between 67 and 223 px as the paper's.
//
// The scales: the smallest side of the smallest scale is 67 (s / sqrt 2 = 67) and the largest
// side of the largest is 223 (s sqrt 2 = 223); the middle scale is their geometric mean. Sides
// are rounded to whole pixels. A box is clipped to the crop (an estimate near the frame's edge).
//
// HLS-valid: C++14, integers only, fixed loop counts.
namespace mcpl {
namespace vision {

struct PixelBox {
  int x0, y0, x1, y1;  // half-open: columns x0 .. x1 - 1, rows y0 .. y1 - 1
};

enum { kCropSide = 300, kProposals = 9 };

// The sides of the 9 boxes, scale-major (small, middle, large) then 1:2, 1:1, 2:1:
// s = 94.75, 122.23, 157.69 px.
inline void proposal_sides(int width[kProposals], int height[kProposals]) {
  static const int w[kProposals] = {67, 95, 134, 86, 122, 173, 112, 158, 223};
  static const int h[kProposals] = {134, 95, 67, 173, 122, 86, 223, 158, 112};
  for (int i = 0; i < kProposals; ++i) {
    width[i] = w[i];
    height[i] = h[i];
  }
}

inline int clamp_int(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The crop of a frame around the estimate (gx, gy): kCropSide a side, or the frame's side when
// the frame is smaller, moved to lie inside the frame.
inline PixelBox crop_around(int gx, int gy, int frame_width, int frame_height) {
  const int w = frame_width < kCropSide ? frame_width : kCropSide;
  const int h = frame_height < kCropSide ? frame_height : kCropSide;
  PixelBox c;
  c.x0 = clamp_int(gx - w / 2, 0, frame_width - w);
  c.y0 = clamp_int(gy - h / 2, 0, frame_height - h);
  c.x1 = c.x0 + w;
  c.y1 = c.y0 + h;
  return c;
}

// The 9 proposals in the crop's coordinates, centred on the estimate, clipped to the crop.
inline void proposals_around(int gx, int gy, const PixelBox& crop, PixelBox out[kProposals]) {
  int w[kProposals], h[kProposals];
  proposal_sides(w, h);
  const int cx = gx - crop.x0, cy = gy - crop.y0;
  const int cw = crop.x1 - crop.x0, ch = crop.y1 - crop.y0;
  for (int i = 0; i < kProposals; ++i) {
    PixelBox b;
    b.x0 = clamp_int(cx - w[i] / 2, 0, cw);
    b.y0 = clamp_int(cy - h[i] / 2, 0, ch);
    b.x1 = clamp_int(cx - w[i] / 2 + w[i], 0, cw);
    b.y1 = clamp_int(cy - h[i] / 2 + h[i], 0, ch);
    out[i] = b;
  }
}

}  // namespace vision
}  // namespace mcpl
