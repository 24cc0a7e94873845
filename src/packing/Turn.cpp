/// @file packing/Turn.cpp
/// @brief Unit moves, rotations (about the COM or a pivot) and contacts of one pellet's turn.
#include "packing/Turn.h"

#include "packing/Probe.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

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

int EngineTurn::moveAlongZ(int sign, int n, const std::function<bool()>& attempt)
{
    // A single move is tryMove()'s own probe, which stops at the first blocked column.
    if (n <= 1) return TurnContext::moveAlongZ(sign, n, attempt);
    // One pass over the columns in probeVerticalMove()'s order. The trial t moves (along
    // z, one voxel at a time) the pellet t voxels from where it is, so the voxel it probes
    // beyond a run (below it for sign -1) is the t-th beyond the run's end, and the first
    // trial that is blocked is the nearest such voxel, over all runs, that blocks: occupied
    // (or outside the grid) and not the pellet's own start voxel. Ties go to the first run
    // in the probe's order, the voxel its probe would report. Only voxels nearer than the
    // best so far are read, so a blocked first trial costs what its single probe costs.
    const VoxelSet& cur = current();
    // The pellet's own start voxels are skipped at every distance: after the first move the
    // trials skip them (selfOrNull()), and the first trial's voxels cannot be among them
    // when the pellet is still at its start (they lie outside its set).
    const VoxelSet* self = &mSt.solid;
    const Ijk from = mP.anchor;
    int blocked = n + 1; // the first blocked trial (n + 1: none of the n)
    // A remembered blocker that a trial's pose reaches answers that trial without its
    // probe (tryMove()), so the pass needs to look only nearer than the first such trial.
    // Read quietly: tryMove() reads a remembered blocker only in the trials it plays.
    for (int m = 0; m < mP.blockerCount; ++m) {
        const Ijk& b = mP.blockers[size_t(m)];
        // The first trial t whose pose holds b: b.k - from.k - sign t in a run [z0, z1].
        int first = blocked;
        const Span *r, *rEnd;
        columnRuns(cur, Ijk{from.i, from.j, 0}, b.i, b.j, r, rEnd);
        for (const int32_t rel = b.k - from.k; r != rEnd; ++r) {
            const int32_t t0 = sign < 0 ? r->z0 - rel : rel - r->z1, t1 = sign < 0 ? r->z1 - rel : rel - r->z0;
            const int32_t t = std::max(t0, 1);
            if (t <= t1) first = std::min(first, t);
        }
        if (first >= blocked) continue;
        const bool occupied = !mOcc.scanSet(b.i, b.j, b.k, b.k, false, [](int32_t) { return false; });
        if (occupied && !setContains(mSt.solid, mSt.anchor, b.i, b.j, b.k)) blocked = first;
    }
    Ijk stop{};
    [[maybe_unused]] bool probed = false; // stop holds the nearest blocking voxel the pass found
    for (int32_t ca = 0; ca < cur.ni() && blocked > 1; ++ca) {
        const int32_t wi = cur.i0() + ca + from.i;
        for (int32_t cb = 0; cb < cur.nj() && blocked > 1; ++cb) {
            const Span* r = cur.columnBegin(ca, cb);
            const Span* rEnd = cur.columnEnd(ca, cb);
            const int32_t wj = cur.j0() + cb + from.j;
            for (const Span* r0 = r; r != rEnd && blocked > 1; ++r) {
                if (runTouchesNext(r, r0, rEnd, sign)) continue;
                const int32_t k1 = (sign < 0 ? r->z0 - 1 : r->z1 + 1) + from.k; // probed by trial 1
                const int32_t kFar = k1 + sign * (blocked - 2);                 // by the last trial that can still come first
                const int32_t lo = std::min(k1, kFar), hi = std::max(k1, kFar);
                auto record = [&](int32_t k) {
                    blocked = std::abs(k - k1) + 1;
                    stop = Ijk{wi, wj, k};
                    probed = true;
                };
                uint64_t bits;
                int32_t base;
                if (mOcc.wordOf(wi, wj, lo, hi, bits, base)) {
                    // The common case, one word: the own voxels masked out at once.
                    if (bits) bits &= ~setBitsInWord(*self, mSt.anchor, wi, wj, base);
                    if (bits) record(base + (sign < 0 ? 63 - __builtin_clzll(bits) : __builtin_ctzll(bits))); // the nearest
                    continue;
                }
                mOcc.scanSet(wi, wj, lo, hi, sign < 0, [&](int32_t k) {
                    if (setContains(*self, mSt.anchor, wi, wj, k)) return true;
                    record(k);
                    return false;
                });
            }
        }
    }
    int moved = 0;
    for (int s = 0; s < n; ++s) {
        if (attempt && !attempt()) continue;
        if (moved + 1 == blocked) {
            // The blocked trial, as tryMove() plays it: a remembered blocker answers first;
            // else the probe reads the blocking voxel (noting a read above the ready top)
            // and remembers it.
            const Ijk to{from.i, from.j, from.k + sign * blocked};
            if (!knownBlocker([&](const Ijk& b) { return setContains(cur, to, b.i, b.j, b.k); })) {
                assert(probed && "a trial blocked by a remembered blocker found none");
                [[maybe_unused]] const bool occupied = mOcc.any(stop.i, stop.j, stop.k, stop.k);
                assert(occupied);
                noteBlocker(stop);
            }
            break;
        }
        ++moved;
    }
    mP.anchor.k += sign * moved;
    return moved;
}

bool EngineTurn::tryRotate(const Vec3d& axis, double angle, const Vec3d& pivot, int maxRise, Vec3d* blocker)
{
    // The COM turns about the pivot: new COM = pivot + R (COM - pivot), COM at the origin.
    // It is rounded to a neighbouring voxel centre at random, each component with the odds
    // that keep its mean, so that a pellet rolling over a contact moves, on average, along
    // the true circle (rounded to the nearest centre, a short roll is no move at all, or
    // a move straight down where the path goes down and sideways).
    const Eigen::AngleAxisd turn(angle, axis);
    const Vec3d com = pivot - turn * pivot;
    const Ijk d{mRng.roundAtRandom(com.x()), mRng.roundAtRandom(com.y()), mRng.roundAtRandom(com.z())};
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
    // A turn that leaves the pellet on the very voxels it holds (any turn of a sphere about
    // its centre, a short turn of another shape) is no move on the lattice.
    if (d.i == 0 && d.j == 0 && d.k == 0 && mP.scratch == cur) return false;
    std::swap(mP.solid, mP.scratch);
    mP.rotated = true;
    mP.rotation = q;
    mP.anchor = at;
    ++mP.rotationsDone;
    return true;
}

bool EngineTurn::tryTranslate(const Ijk& d)
{
    if (d.i == 0 && d.j == 0 && d.k == 0) return false;
    const Ijk to{mP.anchor.i + d.i, mP.anchor.j + d.j, mP.anchor.k + d.k};
    const VoxelSet& cur = current();
    if (knownBlocker([&](const Ijk& b) { return setContains(cur, to, b.i, b.j, b.k); })) return false;
    Ijk first{};
    const bool free = probeDifference(mOcc, cur, to, &cur, mP.anchor, selfOrNull(), mSt.anchor, [&](int32_t i, int32_t j, int32_t k) {
        first = Ijk{i, j, k};
        return false;
    });
    if (!free) {
        noteBlocker(first);
        return false;
    }
    mP.anchor = to;
    return true;
}

void EngineTurn::contactsOf(int axis, int sign, std::vector<Contact>& out)
{
    out.clear();
    const Ijk a = mP.anchor;
    const VoxelSet& cur = current();
    Vec3d normal = Vec3d::Zero();
    normal[axis] = -double(sign);
    auto hit = [&](int32_t i, int32_t j, int32_t k) {
        out.push_back({Vec3d(i - a.i, j - a.j, k - a.k), normal});
        return true;
    };
    if (axis == 2) probeVerticalMove(mOcc, cur, a, sign, selfOrNull(), mSt.anchor, hit);
    else probeDifference(mOcc, cur, offsetIjk(a, axis, sign), &cur, a, selfOrNull(), mSt.anchor, hit);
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
