/// @file packing/Turn.cpp
/// @brief Unit moves, rotations (about the COM or a pivot) and contacts of one pellet's turn.
#include "packing/Turn.h"

#include "packing/Probe.h"

#include <cassert>
#include <cmath>

namespace vdbpack::detail {

EngineTurn::EngineTurn(const Occupancy& occ, const PelletState& st, Proposal& p, StepRandom& rng,
                       const PackParams& params, double h, int stepVoxels)
    : mOcc(occ), mSt(st), mP(p), mRng(rng), mParams(params), mH(h), mStepVoxels(stepVoxels)
{
}

template <typename InTrial>
const Ijk* EngineTurn::knownBlocker(InTrial&& inTrial) const
{
    for (int n = 0; n < mP.blockerCount; ++n) {
        const Ijk& b = mP.blockers[size_t(n)];
        if (inTrial(b) && mOcc.any(b.i, b.j, b.k, b.k) && !setContains(mSt.solid, mSt.anchor, b.i, b.j, b.k)) return &b;
    }
    return nullptr;
}

bool EngineTurn::tryMove(int axis, int sign, std::vector<Contact>* contacts)
{
    const Ijk to = offsetIjk(mP.anchor, axis, sign);
    const VoxelSet& cur = current();
    // A trial that must gather every contact needs the full probe.
    if (!contacts && knownBlocker([&](const Ijk& b) { return setContains(cur, to, b.i, b.j, b.k); })) {
        assert(!probeDifference(mOcc, cur, to, &cur, mP.anchor, selfOrNull(), mSt.anchor,
                                [](int32_t, int32_t, int32_t) { return false; }) &&
               "a remembered blocker rejected a free move");
        return false;
    }
    bool blocked = false;
    Ijk first{};
    Vec3d normal = Vec3d::Zero();
    normal[axis] = -double(sign);
    auto hit = [&](int32_t i, int32_t j, int32_t k) {
        if (!blocked) first = Ijk{i, j, k};
        blocked = true;
        if (!contacts) return false;
        contacts->push_back({Vec3d(i - mP.anchor.i, j - mP.anchor.j, k - mP.anchor.k), normal});
        return true;
    };
    if (axis == 2) probeVerticalMove(mOcc, cur, mP.anchor, sign, selfOrNull(), mSt.anchor, hit);
    else probeDifference(mOcc, cur, to, &cur, mP.anchor, selfOrNull(), mSt.anchor, hit);
    if (!blocked) mP.anchor = to;
    else noteBlocker(first);
    return !blocked;
}

bool EngineTurn::tryRotate(const Vec3d& axis, double angle, const Vec3d& pivot, int maxRise, Vec3d* blocker)
{
    // The COM turns about the pivot: new COM = pivot + R (COM - pivot), COM at the origin.
    const Eigen::AngleAxisd turn(angle, axis);
    const Vec3d com = pivot - turn * pivot;
    const Ijk d{int32_t(std::lround(com.x())), int32_t(std::lround(com.y())), int32_t(std::lround(com.z()))};
    if (d.k > maxRise) return false;
    ++mP.rotationsTried;
    const Quatd q = (turn * mP.rotation).normalized();
    const Pose pose = anchorPose(q, mH);
    const VoxelSet& cur = current();
    const VoxelSet* self = selfOrNull();
    const Ijk from = mP.anchor;
    const Ijk at{from.i + d.i, from.j + d.j, from.k + d.k};
    // Voxelise column by column and probe each new column at once: most rotation trials
    // are blocked, and the first colliding column ends the trial.
    Ijk first{};
    auto probe = [&](int32_t i, int32_t j, const Span* b, const Span* e) {
        const int32_t wi = i + at.i, wj = j + at.j;
        const Span *cb, *ce;
        columnRuns(cur, from, wi, wj, cb, ce);
        return probeColumn(mOcc, wi, wj, b, e, at.k, cb, ce, from.k, self, mSt.anchor,
                           [&](int32_t hi, int32_t hj, int32_t hk) {
                               first = Ijk{hi, hj, hk};
                               return false;
                           });
    };
    const PosedColumns posed(*mSt.shape, pose, mH);
    bool free;
    if (const Ijk* known = knownBlocker([&](const Ijk& b) { return posed.contains(b.i - at.i, b.j - at.j, b.k - at.k); })) {
#ifndef NDEBUG // debug builds check the shortcut against the full trial
        assert(!voxelizeInto(mP.scratch, *mSt.shape, pose, mH, probe) && "a remembered blocker rejected a free rotation");
#endif
        free = false;
        first = *known;
    } else {
        free = voxelizeInto(mP.scratch, *mSt.shape, pose, mH, probe);
        if (!free) noteBlocker(first);
    }
    if (!free) {
        if (blocker) *blocker = Vec3d(first.i - from.i, first.j - from.j, first.k - from.k);
        return false;
    }
    std::swap(mP.solid, mP.scratch);
    mP.rotated = true;
    mP.rotation = q;
    mP.anchor = at;
    ++mP.rotationsDone;
    return true;
}

void EngineTurn::contactsBelow(std::vector<Contact>& out)
{
    out.clear();
    const Ijk a = mP.anchor;
    const VoxelSet& cur = current();
    const Vec3d up(0, 0, 1);
    probeVerticalMove(mOcc, cur, a, -1, selfOrNull(), mSt.anchor, [&](int32_t i, int32_t j, int32_t k) {
        out.push_back({Vec3d(i - a.i, j - a.j, k - a.k), up});
        return true;
    });
}

void EngineTurn::noteBlocker(const Ijk& b)
{
    for (int n = 0; n < mP.blockerCount; ++n)
        if (sameIjk(mP.blockers[size_t(n)], b)) return;
    mP.blockers[size_t(mP.blockerNext)] = b;
    mP.blockerNext = (mP.blockerNext + 1) % int(mP.blockers.size());
    mP.blockerCount = std::min(mP.blockerCount + 1, int(mP.blockers.size()));
}

} // namespace vdbpack::detail
