/// @file packing/Commit.h
/// @brief The commit phase of a step (private to src/packing): the proposals of the turns,
/// computed in parallel against the state at the start of the step, are accepted or
/// rejected in pellet-id order and then written into the occupancy in parallel, so the
/// bed never depends on the thread count.
#pragma once

#include "packing/EngineState.h"
#include "packing/Occupancy.h"

#include <cstdint>
#include <vector>

namespace vdbpack::detail {

/// What the commits of a run counted.
struct CommitCounts {
    int64_t turns = 0;
    int64_t rotationsTried = 0, rotationsDone = 0;
    int64_t conflicts = 0; ///< proposals rejected because of a neighbour's move in the same step
};

/// Commit the proposals of the pellets @a mobile (indices into @a pellets, in id order).
/// A proposal was checked against the state at the start of the step, so it can only
/// collide with the new voxels of pellets committed before it in this step: it is checked
/// against those whose boxes touch its own, and rejected on overlap. The occupancy must
/// hold allocated chunks wherever the moves write (Occupancy::allocateThrough()).
void commitTurns(Occupancy& occ, std::vector<PelletState>& pellets, std::vector<Proposal>& proposals,
                 const std::vector<size_t>& mobile, CommitCounts& counts);

} // namespace vdbpack::detail
