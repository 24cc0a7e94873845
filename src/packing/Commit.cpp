/// @file packing/Commit.cpp
/// @brief Commits of one step: decided in pellet-id order, written in parallel.
#include "packing/Commit.h"

#include "packing/Probe.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <utility>

namespace vdbpack::detail {

namespace {

/// Columns along i of one stripe of the parallel writes: narrow enough that a step's
/// moves (a pellet spans 25-90 columns at the usual resolutions) give both threads work,
/// wide enough that a stripe is more than its task's overhead.
constexpr int32_t STRIPE_COLUMNS = 8;

} // namespace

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

    // 2. Write. The voxels the accepted moves clear and set are all different: a move's
    //    new voxels were free at the start of the step (so they are no other pellet's old
    //    voxels) and overlap no other accepted move's new voxels (1.), so the grid ends the
    //    same whatever the order of the writes (docs/engine.md, "One step"). On several
    //    threads the columns are split into stripes of whole columns along i: a task writes
    //    every move's voxels in its stripe, so no two tasks write the same 64-voxel word and
    //    the writes need no atomics.
    auto commitState = [&](size_t idx) {
        PelletState& st = pellets[idx];
        Proposal& p = proposals[idx];
        st.anchor = p.anchor;
        if (p.rotated) {
            std::swap(st.solid, p.solid);
            st.rotation = p.rotation;
        }
    };
    if (tbb::this_task_arena::max_concurrency() == 1) {
        for (const auto& [box, idx] : moved) {
            moveSet(occ, pellets[idx].solid, pellets[idx].anchor, newSolid(idx), proposals[idx].anchor);
            commitState(idx);
        }
        return;
    }
    if (moved.empty()) return;
    // The columns i each move writes: those of its old and its new solid.
    std::vector<std::pair<int32_t, int32_t>> spans(moved.size());
    int32_t iMin = INT32_MAX, iMax = INT32_MIN;
    for (size_t m = 0; m < moved.size(); ++m) {
        const size_t idx = moved[m].second;
        const Box old = boxOf(pellets[idx].solid, pellets[idx].anchor);
        spans[m] = {std::min(old.lo[0], moved[m].first.lo[0]), std::max(old.hi[0], moved[m].first.hi[0])};
        iMin = std::min(iMin, spans[m].first);
        iMax = std::max(iMax, spans[m].second);
    }
    const int32_t stripes = (iMax - iMin) / STRIPE_COLUMNS + 1;
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, stripes, 1), [&](const tbb::blocked_range<int32_t>& r) {
        const int32_t lo = iMin + r.begin() * STRIPE_COLUMNS, hi = iMin + r.end() * STRIPE_COLUMNS - 1;
        for (size_t m = 0; m < moved.size(); ++m) {
            if (spans[m].second < lo || spans[m].first > hi) continue;
            const size_t idx = moved[m].second;
            moveSet(occ, pellets[idx].solid, pellets[idx].anchor, newSolid(idx), proposals[idx].anchor,
                    WriteMode::OwnColumns, lo, hi);
        }
    });
    for (const auto& [box, idx] : moved) commitState(idx);
}

} // namespace vdbpack::detail
