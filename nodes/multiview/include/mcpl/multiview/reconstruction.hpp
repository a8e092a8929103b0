#pragma once
// One instant's 3D people from every camera's 2D skeletons: the association across views, then
// the triangulation of each person's joints. Also the seed's method for comparison: the first
// skeleton of each camera taken as the one person.
#include <array>
#include <vector>

#include "mcpl/multiview/association.hpp"
#include "mcpl/multiview/triangulation.hpp"

namespace mcpl::multiview {

struct ReconstructionOptions {
  AssociationOptions association;
  TriangulationOptions triangulation;
  bool associate = true;  // false: the first skeleton per camera is the one person (the seed)
  int min_joints = 3;     // a person with fewer joints triangulated is dropped
  // Two people of one instant cannot stand in one place: when the joints two reconstructed people
  // share are this close on average (at least 3 of them), they are one person split by the
  // association (a camera whose skeleton agreed with neither group well enough, say), and the
  // one seen by fewer views is dropped. 0: keep both.
  double duplicate_mm = 150;
};

struct Reconstruction {
  std::vector<Person3d> people;
  // Per person and joint: the mean confidence of the views used (0 for a missing joint).
  std::vector<std::array<double, kJoints>> confidence;
  int unmatched = 0;  // skeletons no other camera agreed with
  int duplicates = 0; // people dropped as another's double
};

// The rule of ReconstructionOptions::duplicate_mm on a reconstruction (reconstruct applies it).
void drop_duplicate_people(Reconstruction& r, double mm);

Reconstruction reconstruct(const std::vector<Camera>& cameras, const std::vector<CameraView>& views, const ReconstructionOptions& o = {});

// Leave-one-camera-out reprojection errors (pixels) of a reconstructed person: for every joint
// that three cameras or more were used for, and each of them, the joint triangulated from the
// others (linear and weighted, no RANSAC) and projected into the one left out, against what that
// camera saw. A check of real reconstructions, where no 3D truth exists.
std::vector<double> leave_one_out_px(const std::vector<Camera>& cameras, const std::vector<CameraView>& views, const Person3d& person,
                                     const TriangulationOptions& o = {});

// The triangulation as the seed's code ran it (pixels through K only, the linear solution, no
// RANSAC, the first skeleton per camera) and as it was meant (with its weighted passes).
ReconstructionOptions seed_as_ran();
ReconstructionOptions seed_as_meant();

}  // namespace mcpl::multiview
