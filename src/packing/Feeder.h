/// @file packing/Feeder.h
/// @brief Feeding the column (docs/engine.md, "Settling, locking, feeding, stopping"; private to src/packing): the sequence of
/// pellet kinds, the feed rate, entry positions in the hopper orifice, the fill level and
/// top-ups.
#pragma once

#include "packing/EngineState.h"
#include "packing/Occupancy.h"
#include "packing/StateBytes.h"

#include <vdbpack/packing/PackInput.h>

#include <climits>
#include <cstdint>
#include <functional>
#include <vector>

namespace vdbpack::detail {

/// The sequence of pellet kinds to feed, fixed by the seed.
class FeedPlan {
public:
    FeedPlan(const Population& pop, uint64_t seed);
    /// @return the number of pellets to feed (LONG_MAX: until the fill height)
    long total() const { return mTotal; }
    /// @return the kind of pellet number n (0-based)
    int kindOf(long n) const;

private:
    const Population& mPop;
    uint64_t mSeed;
    std::vector<int> mSequence;
    long mTotal = 0;
};

class Feeder {
public:
    /// Adds a pellet of kind @a kind with solid @a s (relative) at anchor @a at when the
    /// place is free; @return true when it did.
    using PlaceFn = std::function<bool(int kind, const Quatd& rotation, const VoxelSet& s, const Ijk& at)>;

    /// @param d  the pellet diameter lengths are counted in (largest d_pv, mm)
    Feeder(const PackInput& bed, const Occupancy& occ, double d);

    /// One step of feeding: stops at the fill height, lets the next pellet enter when the
    /// feed rate allows and a free place in the orifice is found.
    /// @param surfaceK  highest voxel of a pellet that has touched something (INT32_MIN: none)
    void feed(int64_t step, const std::vector<PelletState>& pellets, int32_t surfaceK, const PlaceFn& place);

    /// @return the number of pellets to feed in all (LONG_MAX: until the fill height)
    long target() const { return mTarget; }
    /// @return true when no pellet is left to feed or waiting to enter
    bool done(long fed) const { return (!mFeeding || fed >= mTarget) && !mPending; }
    /// @return true when a pellet found no free entry place for feed_block_limit steps
    bool blocked() const { return mBlocked; }
    /// At the end of a run fed to a fill height: when the settled surface lies more than
    /// fill_tolerance pellet diameters below it, feeding resumes. @return true when it did
    bool topUp(int64_t step, const std::vector<PelletState>& pellets);
    int topUps() const { return mTopUps; }
    /// @return the last measured fill level (mm; 0 when not measured)
    double fillLevel() const { return mFillLevel; }
    /// @return the bed surface now (mm): the median over the free cross-section, in cells
    ///         of about d/4, of the top of the pellets that have landed
    double measureFillLevel(const std::vector<PelletState>& pellets) const;

    /// Append what the feeder carries from one step to the next (a checkpoint's part).
    void saveState(StateWriter& out) const;
    /// Read back what saveState() wrote, for the bed it was written for; the pellet
    /// waiting to enter is voxelised again from its kind and rotation.
    /// @throws PackError when the state names a kind the bed does not have
    void loadState(StateReader& in);

private:
    const PackInput& mBed;
    const Occupancy& mOcc;
    double mH, mD;
    double mFeedRate; ///< pellets per 100 steps (effectiveFeedRate)
    FeedPlan mPlan;
    long mTarget;
    bool mFeeding = true;
    int64_t mFeedFrom = 0; ///< step from which the feed rate counts (a top-up restarts it)
    long mFedAtResume = 0; ///< pellets fed when it did
    // The pellet waiting to enter.
    bool mPending = false;
    Quatd mPendingRotation;
    VoxelSet mPendingSolid;
    int mPendingKind = 0;
    Reach mPendingReach;  // its bounding sphere's columns: the orifice keeps them inside
    int64_t mPendingSince = 0;
    bool mBlocked = false;
    int mTopUps = 0;
    double mFillLevel = 0;
};

} // namespace vdbpack::detail
