/// @file packing/Commit.cpp
/// @brief Commits of one step: decided in pellet-id order, written in parallel.
#include "packing/Commit.h"

#include "packing/Probe.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <utility>

namespace vdbpack::detail {

void commitTurns(Occupancy& occ, std::vector<PelletState>& pellets, std::vector<Proposal>& proposals,
                 const std::vector<size_t>& mobile, CommitCounts& counts)
{
    // 1. Decide, in id order. Whether a proposal stands depends only on the proposals
    //    accepted before it (their new solids), never on the occupancy, so every decision
    //    is made before anything is written.
    std::vector<std::pair<Box, size_t>> moved; // proposals accepted in this step, with their new boxes
    auto newSolid = [&](size_t idx) -> const VoxelSet& { return proposals[idx].rotated ? proposals[idx].solid : pellets[idx].solid; };
    for (size_t idx : mobile) {
        PelletState& st = pellets[idx];
        Proposal& p = proposals[idx];
        ++counts.turns;
        counts.rotationsTried += p.rotationsTried;
        counts.rotationsDone += p.rotationsDone;
        p.rotationsTried = p.rotationsDone = 0;
        if (p.touched && st.status == PelletStatus::Falling) {
            st.status = PelletStatus::Mobile;
            st.refK = st.anchor.k;
            st.still = 0;
        }
        if (!p.rotated && sameIjk(p.anchor, st.anchor)) continue;
        const VoxelSet& next = newSolid(idx);
        const Box box = boxOf(next, p.anchor);
        bool conflict = false;
        for (const auto& [b, other] : moved) {
            if (!b.touches(box)) continue;
            const Ijk& qa = proposals[other].anchor;
            if (next.overlapCount(newSolid(other), p.anchor.i - qa.i, p.anchor.j - qa.j, p.anchor.k - qa.k) != 0) {
                conflict = true;
                break;
            }
        }
        if (conflict) {
            ++counts.conflicts;
            continue;
        }
        moved.push_back({box, idx});
    }

    // 2. Write, in parallel. The voxels the accepted moves clear and set are all
    //    different: a move's new voxels were free at the start of the step (so they are no
    //    other pellet's old voxels) and overlap no other accepted move's new voxels (1.).
    //    Only 64-voxel words are shared, and they are updated atomically, so the grid ends
    //    the same whatever the order (docs/engine.md, "One step"). On one thread nothing
    //    runs at the same time, and plain writes set the same bits.
    const WriteMode mode = tbb::this_task_arena::max_concurrency() > 1 ? WriteMode::Shared : WriteMode::Exclusive;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, moved.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t m = r.begin(); m != r.end(); ++m) {
            const size_t idx = moved[m].second;
            PelletState& st = pellets[idx];
            Proposal& p = proposals[idx];
            moveSet(occ, st.solid, st.anchor, newSolid(idx), p.anchor, mode);
            st.anchor = p.anchor;
            if (p.rotated) {
                std::swap(st.solid, p.solid);
                st.rotation = p.rotation;
            }
        }
    });
}

} // namespace vdbpack::detail
