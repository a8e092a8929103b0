// The NBP kernels in fixed point (C++14, as the HLS front end compiles them), against the same
// kernels in double: the pairwise potential of a revolute joint, a message's neighbour weight
// through P pairwise cores and the adder tree, the message memory's normalisation, the
// resampler and the belief update; the belief sampler's proposal with the project's own random
// engine (mcpl::Rng, which a lowered design draws from). Part of kernels_cxx14; returns the number of wrong results.
#include <stdio.h>

#include "cxx14_checks.hpp"

#include "ap_fixed.h"
#include "mcpl/nbp/belief.hpp"
#include "mcpl/nbp/neighbour.hpp"
#include "mcpl/nbp/proposal.hpp"
#include "mcpl/runtime/rng.hpp"

namespace {

typedef ap_fixed<32, 8, AP_RND, AP_SAT> Fx;
using namespace mcpl::nbp;
using mcpl::geometry::DualQuat;
using mcpl::geometry::Vec3;

int wrong = 0;
void expect(bool ok, const char* what) { mcpl_cxx14::expect(wrong, ok, what); }
double gap(double a, double b) { return a < b ? b - a : a - b; }

using mcpl_cxx14::Script;

const int kM = 64, kCores = 3;

}  // namespace

int check_nbp() {
  // A revolute joint about z through (0.02, 0, 0), limits [-0.5, 0.8] rad.
  JointModel<double> j;
  j.kind = JointKind::revolute;
  j.origin = mcpl::geometry::from_translation(Vec3<double>{0.05, 0.0, 0.0});
  j.axis = Vec3<double>{0.0, 0.0, 1.0};
  j.axis_point = Vec3<double>{0.02, 0.0, 0.0};
  j.lower = -0.5;
  j.upper = 0.8;
  const JointModel<Fx> jf = cast<Fx>(j);
  Script gd = {7}, gf = {7};
  const Vec3<double> lo = {-0.1, -0.1, 0.5}, hi = {0.1, 0.1, 0.8};
  const DualQuat<double> xs = mcpl::geometry::random_pose(gd, lo, hi);
  const DualQuat<Fx> xsf = mcpl::geometry::random_pose(gf, mcpl::geometry::cast<Fx>(lo), mcpl::geometry::cast<Fx>(hi));
  // The incoming message: poses of t compatible with xs, jittered; weights uniform in [0, 1).
  DualQuat<double> xt[kM];
  DualQuat<Fx> xtf[kM];
  double w[kM];
  Fx wf[kM];
  for (int k = 0; k < kM; ++k) {
    xt[k] = jitter(pairwise_sample(j, xs, true, gd), gd, 0.01, 0.1);
    xtf[k] = jitter(pairwise_sample(jf, xsf, true, gf), gf, Fx(0.01), Fx(0.1));
    w[k] = gd.uniform();
    wf[k] = Fx(gf.uniform());
  }
  double max_psi_gap = 0;
  for (int k = 0; k < kM; ++k) {
    const double a = pairwise_potential(j, xs, xt[k], 0.1, 20.0);
    const double b = pairwise_potential(jf, xsf, xtf[k], Fx(0.1), Fx(20.0)).to_double();
    if (gap(a, b) > max_psi_gap) max_psi_gap = gap(a, b);
  }
  expect(max_psi_gap < 2e-3, "pairwise potential in fixed point against double");

  double terms[kM];
  Fx termsf[kM];
  for (int c = 0; c < kCores; ++c) {
    pairwise_core<kM>(j, true, xs, xt, w, partition(kM, c, kCores), 0.1, 20.0, terms);
    pairwise_core<kM>(jf, true, xsf, xtf, wf, partition(kM, c, kCores), Fx(0.1), Fx(20.0), termsf);
  }
  const double wn = adder_tree<kM>(terms, kM), wnf = adder_tree<kM>(termsf, kM).to_double();
  expect(wn > 1.0 && gap(wn, wnf) < 0.05, "neighbour weight (pairwise cores and adder tree) in fixed point against double");

  // The message memory, then the belief update of a node with this one message.
  double weights[kM], unary[kM];
  Fx weightsf[kM], unaryf[kM];
  for (int k = 0; k < kM; ++k) {
    weights[k] = merge_weights(w[k], 2.0);
    weightsf[k] = merge_weights(wf[k], Fx(2.0));
    unary[k] = k == 10 || k == 20 ? 1.0 : 0.01;
    unaryf[k] = Fx(unary[k]);
  }
  normalise_weights<kM>(weights, kM);
  normalise_weights<kM>(weightsf, kM);
  double sum = 0;
  for (int k = 0; k < kM; ++k) sum += weightsf[k].to_double();
  expect(gap(sum, 1.0) < 1e-5, "normalised fixed-point weights sum to one");
  double combined[kM];
  Fx combinedf[kM];
  int picks[kM], picksf[kM];
  DualQuat<double> out[kM];
  DualQuat<Fx> outf[kM];
  const bool ok = belief_update<1, kM>(1, kM, xt, weights, unary, gd, combined, picks, out);
  const bool okf = belief_update<1, kM>(1, kM, xtf, weightsf, unaryf, gf, combinedf, picksf, outf);
  int same = 0, favourite = 0;
  for (int k = 0; k < kM; ++k) {
    same += picks[k] == picksf[k];
    favourite += picksf[k] == 10 || picksf[k] == 20;
  }
  expect(ok && okf && same >= kM - 2, "resampled picks in fixed point against double");
  expect(favourite * 2 > kM, "the unary's favourites take most of the belief");
  expect(estimate_slot<kM>(combinedf, kM) == estimate_slot<kM>(combined, kM), "estimate in fixed point against double");
  return wrong;
}

// The proposal back-projects pixels through the camera (focal lengths and pixel indices in the
// hundreds): its format needs more integer bits than a pose's.
typedef ap_fixed<40, 12, AP_RND, AP_SAT> Px;

int check_proposal() {
  // A 4 x 4 mask at 0.6 m, a camera of 500 px focal length; a node with a mask frame.
  ProposalConfig<double> c = {};
  c.camera = {500.0, 500.0, 320.0, 240.0};
  MaskPixelOf<double> mask[16];
  MaskPixelOf<Px> maskf[16];
  for (int k = 0; k < 16; ++k) {
    mask[k] = {300 + k % 4, 200 + k / 4, 0.6 + 0.001 * k};
    maskf[k] = {mask[k].u, mask[k].v, Px(mask[k].z)};
  }
  c.pixels = 16;
  c.depth_offset = 0.01;
  c.centre = Vec3<double>{0.0, 0.01, 0.0};
  c.orientations = 2;
  c.orientation[0] = mcpl::geometry::Quat<double>::identity();
  c.orientation[1] = mcpl::geometry::Quat<double>{0.0, 1.0, 0.0, 0.0};
  c.mask_point = Vec3<double>{-0.02, -0.03, 0.61};
  ProposalConfig<Px> cf = {};
  cf.camera = {Px(500.0), Px(500.0), Px(320.0), Px(240.0)};
  cf.pixels = 16;
  cf.depth_offset = Px(0.01);
  cf.centre = mcpl::geometry::cast<Px>(c.centre);
  cf.orientations = 2;
  cf.orientation[0] = mcpl::geometry::cast<Px>(c.orientation[0]);
  cf.orientation[1] = mcpl::geometry::cast<Px>(c.orientation[1]);
  cf.mask_point = mcpl::geometry::cast<Px>(c.mask_point);
  double worst = 0;
  for (int i = 0; i < 8; ++i) {
    mcpl::Rng gd(static_cast<unsigned long>(100 + i)), gf(static_cast<unsigned long>(100 + i));
    const DualQuat<double> x = init_proposal(c, mask, i, gd);
    const DualQuat<Px> xf = init_proposal(cf, maskf, i, gf);
    const Vec3<double> t = mcpl::geometry::translation(x);
    const Vec3<Px> tf = mcpl::geometry::translation(xf);
    const double d = gap(t.x, tf.x.to_double()) + gap(t.y, tf.y.to_double()) + gap(t.z, tf.z.to_double());
    if (d > worst) worst = d;
    // At a pixel the point (the frame's origin plus the rotated centre) is on the pixel's ray.
    if (i % 2 == 0) {
      const Vec3<double> p = t + mcpl::geometry::rotate(x.real, c.centre);
      const double u = 500.0 * p.x / p.z + 320.0, v = 500.0 * p.y / p.z + 240.0;
      expect(u >= 299.5 && u <= 303.5 && v >= 199.5 && v <= 203.5, "a pixel proposal lies on a mask pixel's ray");
    }
  }
  expect(worst < 1e-4, "the proposal in fixed point against double");
  // The sampler with no reinit share is the jitter alone: the same draws as jitter().
  BeliefSampleConfig<double> s = {};
  s.sigma_t = 0.01;
  s.sigma_r = 0.1;
  s.reinit = 0.0;
  const DualQuat<double> b = mcpl::geometry::from_translation(Vec3<double>{0.0, 0.0, 0.5});
  mcpl::Rng g1(5), g2(5);
  const DualQuat<double> a = belief_sample(s, c, mask, 0, b, false, b, g1);
  g2.uniform();
  const DualQuat<double> e = jitter(b, g2, 0.01, 0.1);
  expect(a.real.w == e.real.w && a.dual.z == e.dual.z, "the belief sampler without reinit is the jitter");
  return wrong;
}
