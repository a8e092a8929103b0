#pragma once
// The master as a graph of the runtime:
//
//   frame_sets -> triangulate (k copies, in set order) -> follow -> publish
//
// frame_sets   the intake from DDS (dds_nodes.hpp): cameras joining, lost, back, ended; each
//              complete set's views selected (stale and backwards ones rejected and counted);
// triangulate  association across views and triangulation of each person: no state, so it
//              can be replicated when there are many people;
// follow       the people's ids from set to set, and the optional smoothing;
// publish      the set to the caller (a JSON line) and to rt/hpe/people3d.
#include <functional>
#include <string>
#include <vector>

#include "mcpl/hpe/dds_nodes.hpp"

namespace mcpl::hpe {

using SetFn = std::function<void(const FrameSet&, const std::vector<multiview::Camera>&)>;

// Runs until every camera that joined has ended or is lost, or max_sets; `on_set` sees each set
// with the cameras it was triangulated with. Throws when no camera comes (the error names the
// domain).
DdsMasterReport run_dds_master(const DdsMasterOptions& o, const SetFn& on_set, const std::function<void(const std::string&)>& say = {});

}  // namespace mcpl::hpe
