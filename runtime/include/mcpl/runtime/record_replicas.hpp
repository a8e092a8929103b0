#pragma once
// What a run would have recorded with a stage replicated differently: the service record of a
// run rewritten for another replica count of one stage, so that replaying it (fifo_sizing.hpp)
// predicts the effect of the replication without running the graph again. This is how stream
// balancing decides (balance.hpp): on the work the record holds, not on a second noisy run.
//
// Two shapes of replicated stage:
//   round_robin  replicate(): token i goes to replica i mod k (name/distribute, name/0 ..
//                name/(k-1), name/collect; "name" alone when k == 1). Each token's work moves
//                with the token; the distribute and collect glue keep their per-token work
//                (none when the record had k == 1, as the glue then did not exist).
//   split        k cores that each take every job and do 1/k of its work (the pairwise cores:
//                name/0 .. name/(k-1), fed by one process that writes each job to every core in
//                turn and drained by one that reads each result from every core in turn). A
//                job's work over all cores is divided evenly among the new cores.
// The rewritten record names its processes and channels as the rebuilt graph would.
#include <cstddef>
#include <string>

#include "mcpl/runtime/profile.hpp"

namespace mcpl {

enum class StageShape { round_robin, split };
std::string to_string(StageShape s);

// The replicas of `stage` in the record (0 if the record has no such stage).
std::size_t replicas_in_record(const ServiceRecord& record, const std::string& stage, StageShape shape);

// The record as if `stage` had `replicas` (>= 1) replicas. Throws std::invalid_argument, naming
// the process, when the stage is not in the record or its operations are not of its shape (a
// round-robin replica must read one token and write one result at a time).
ServiceRecord with_replicas(const ServiceRecord& record, const std::string& stage, StageShape shape, std::size_t replicas);

}  // namespace mcpl
