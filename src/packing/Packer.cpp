/// @file packing/Packer.cpp
/// @brief The packing engine: feeding, the time step, settling, locking and stopping.
#include <vdbpack/packing/Packer.h>

#include "packing/Occupancy.h"
#include "packing/Probe.h"

#include <vdbpack/Error.h>
#include <vdbpack/packing/MotionModel.h>
#include <vdbpack/packing/Random.h>

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <climits>
#include <cmath>
#include <numeric>

namespace vdbpack {

using detail::Occupancy;

namespace {

/// Random stream of the feeder (pellet ids start at 1).
constexpr uint32_t FEEDER_STREAM = 0;
/// Entry positions tried per step for a pellet waiting to enter.
constexpr int SPAWN_ATTEMPTS = 20;
/// Steps between two checks of the fill level (feed.fill_height).
constexpr int64_t FILL_CHECK_STEPS = 10;

struct PelletState {
    int id = 0;
    int kind = 0;
    const Shape* shape = nullptr;
    Ijk anchor;                 ///< voxel holding the COM (the COM is at its centre)
    Quatd rotation = Quatd::Identity();
    VoxelSet solid;             ///< voxels relative to the anchor
    PelletStatus status = PelletStatus::Falling;
    int32_t refK = 0;           ///< settling reference height (voxel index of the COM)
    int still = 0;              ///< turns since the pellet last sank below the reference
    double maxAngle = 0;        ///< rotation cap (radians)
};

/// One turn's outcome, computed against the state at the start of the step.
struct Proposal {
    Ijk anchor;
    Quatd rotation;
    bool rotated = false;
    bool touched = false;
    VoxelSet solid;    ///< new solid when rotated
    VoxelSet scratch;  ///< rotation trial storage
    int64_t rotationsTried = 0, rotationsDone = 0;
    /// Voxels that blocked this pellet's recent trials (kept across steps). A trial pose
    /// that holds one of them while it is still occupied by another body is blocked, and
    /// is rejected without the full probe: the answer is the probe's, only sooner.
    std::array<Ijk, 8> blockers{};
    int blockerCount = 0, blockerNext = 0;
};

struct Box {
    int32_t lo[3], hi[3];
    bool intersects(const Box& o) const
    {
        for (int a = 0; a < 3; ++a)
            if (hi[a] + 1 < o.lo[a] || o.hi[a] + 1 < lo[a]) return false;
        return true;
    }
    void expand(const Box& o)
    {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], o.lo[a]);
            hi[a] = std::max(hi[a], o.hi[a]);
        }
    }
};

Box boxOf(const VoxelSet& s, const Ijk& at)
{
    return Box{{s.i0() + at.i, s.j0() + at.j, s.kMin() + at.k},
               {s.i0() + s.ni() - 1 + at.i, s.j0() + s.nj() - 1 + at.j, s.kMax() + at.k}};
}

bool sameIjk(const Ijk& a, const Ijk& b) { return a.i == b.i && a.j == b.j && a.k == b.k; }

/// The TurnContext of one pellet in one step.
class EngineTurn final : public TurnContext {
public:
    EngineTurn(const Occupancy& occ, const PelletState& st, Proposal& p, StepRandom& rng,
               const PackParams& params, double h)
        : mOcc(occ), mSt(st), mP(p), mRng(rng), mParams(params), mH(h)
    {
    }

    StepRandom& random() override { return mRng; }
    const PackParams& params() const override { return mParams; }
    double maxRotationAngle() const override { return mSt.maxAngle; }
    double boundingRadiusVoxels() const override { return mSt.shape->boundingRadius() / mH; }

    bool tryMove(int axis, int sign, std::vector<Contact>* contacts) override
    {
        const Ijk to = detail::offsetIjk(mP.anchor, axis, sign);
        const VoxelSet& cur = current();
        // A trial that must gather every contact needs the full probe.
        if (!contacts && knownBlocker([&](const Ijk& b) { return detail::setContains(cur, to, b.i, b.j, b.k); })) {
            assert(!detail::probeDifference(mOcc, cur, to, &cur, mP.anchor, selfOrNull(), mSt.anchor,
                                            [](int32_t, int32_t, int32_t) { return false; }) &&
                   "a remembered blocker rejected a free move");
            return false;
        }
        bool blocked = false;
        Ijk first{};
        Vec3d normal = Vec3d::Zero();
        normal[axis] = -double(sign);
        detail::probeDifference(mOcc, cur, to, &cur, mP.anchor, selfOrNull(), mSt.anchor,
                                [&](int32_t i, int32_t j, int32_t k) {
                                    if (!blocked) first = Ijk{i, j, k};
                                    blocked = true;
                                    if (!contacts) return false;
                                    contacts->push_back({Vec3d(i - mP.anchor.i, j - mP.anchor.j, k - mP.anchor.k), normal});
                                    return true;
                                });
        if (!blocked) mP.anchor = to;
        else noteBlocker(first);
        return !blocked;
    }

    bool tryRotate(const Vec3d& axis, double angle) override
    {
        ++mP.rotationsTried;
        const Quatd q = (Eigen::AngleAxisd(angle, axis) * mP.rotation).normalized();
        Pose pose;
        pose.com = Vec3d(voxelCentre(0, mH), voxelCentre(0, mH), voxelCentre(0, mH));
        pose.rotation = q;
        // Voxelise column by column and probe each new column at once: most rotation
        // trials are blocked, and the first colliding column ends the trial.
        const VoxelSet& cur = current();
        const VoxelSet* self = selfOrNull();
        const Ijk at = mP.anchor;
        Ijk first{};
        auto probe = [&](int32_t i, int32_t j, const Span* b, const Span* e) {
            const int32_t wi = i + at.i, wj = j + at.j;
            const Span *cb, *ce;
            detail::columnRuns(cur, at, wi, wj, cb, ce);
            return detail::probeColumn(mOcc, wi, wj, b, e, at.k, cb, ce, at.k, self, mSt.anchor,
                                       [&](int32_t hi, int32_t hj, int32_t hk) {
                                           first = Ijk{hi, hj, hk};
                                           return false;
                                       });
        };
        const PosedColumns posed(*mSt.shape, pose, mH);
        if (knownBlocker([&](const Ijk& b) { return posed.contains(b.i - at.i, b.j - at.j, b.k - at.k); })) {
#ifndef NDEBUG // debug builds check the shortcut against the full trial
            assert(!voxelizeInto(mP.scratch, *mSt.shape, pose, mH, probe) && "a remembered blocker rejected a free rotation");
#endif
            return false;
        }
        const bool free = voxelizeInto(mP.scratch, *mSt.shape, pose, mH, probe);
        if (!free) {
            noteBlocker(first);
            return false;
        }
        std::swap(mP.solid, mP.scratch);
        mP.rotated = true;
        mP.rotation = q;
        ++mP.rotationsDone;
        return true;
    }

    void startContactsBelow(std::vector<Contact>& out) override
    {
        // The pose at the start of the turn is the one in the occupancy: no self to skip.
        out.clear();
        const Ijk& a = mSt.anchor;
        const Vec3d up(0, 0, 1);
        detail::probeDifference(mOcc, mSt.solid, detail::offsetIjk(a, 2, -1), &mSt.solid, a, nullptr, a,
                                [&](int32_t i, int32_t j, int32_t k) {
                                    out.push_back({Vec3d(i - a.i, j - a.j, k - a.k), up});
                                    return true;
                                });
    }

private:
    const VoxelSet& current() const { return mP.rotated ? mP.solid : mSt.solid; }

    /// Remember a voxel that blocked a trial (a small ring buffer, no duplicates).
    void noteBlocker(const Ijk& b)
    {
        for (int n = 0; n < mP.blockerCount; ++n)
            if (sameIjk(mP.blockers[size_t(n)], b)) return;
        mP.blockers[size_t(mP.blockerNext)] = b;
        mP.blockerNext = (mP.blockerNext + 1) % int(mP.blockers.size());
        mP.blockerCount = std::min(mP.blockerCount + 1, int(mP.blockers.size()));
    }

    /// @return true when a remembered blocker lies in the trial pose (@a inTrial) and is
    /// occupied by another body now. The full probe would then find it (or another
    /// blocker first): it visits every occupied voxel of the trial pose that is not the
    /// current pose (free, so it holds no other body) and not this pellet's own voxels.
    template <typename InTrial>
    bool knownBlocker(InTrial&& inTrial) const
    {
        for (int n = 0; n < mP.blockerCount; ++n) {
            const Ijk& b = mP.blockers[size_t(n)];
            if (inTrial(b) && mOcc.any(b.i, b.j, b.k, b.k) && !detail::setContains(mSt.solid, mSt.anchor, b.i, b.j, b.k))
                return true;
        }
        return false;
    }
    /// The pellet's own voxels at the start of the step must be ignored once the trial
    /// pose differs from it (they are still set in the occupancy).
    const VoxelSet* selfOrNull() const
    {
        return (!mP.rotated && sameIjk(mP.anchor, mSt.anchor)) ? nullptr : &mSt.solid;
    }

    const Occupancy& mOcc;
    const PelletState& mSt;
    Proposal& mP;
    StepRandom& mRng;
    const PackParams& mParams;
    double mH;
};

/// The sequence of pellet kinds to feed, fixed by the seed.
class FeedPlan {
public:
    FeedPlan(const Population& pop, uint64_t seed) : mPop(pop), mSeed(seed)
    {
        bool allCounts = !pop.kinds.empty();
        for (const auto& k : pop.kinds) allCounts = allCounts && k.count > 0;
        std::vector<long> counts;
        if (allCounts) {
            for (const auto& k : pop.kinds) counts.push_back(k.count);
        } else if (pop.totalCount > 0) {
            // Largest-remainder rounding of the number fractions.
            long assigned = 0;
            std::vector<std::pair<double, size_t>> rest;
            for (size_t n = 0; n < pop.kinds.size(); ++n) {
                const double exact = pop.kinds[n].fraction * double(pop.totalCount);
                counts.push_back(long(std::floor(exact)));
                assigned += counts.back();
                rest.push_back({exact - std::floor(exact), n});
            }
            std::stable_sort(rest.begin(), rest.end(), [](auto& x, auto& y) { return x.first > y.first; });
            for (size_t n = 0; assigned < pop.totalCount && n < rest.size(); ++n, ++assigned) ++counts[rest[n].second];
        }
        if (!counts.empty()) {
            for (size_t n = 0; n < counts.size(); ++n) mSequence.insert(mSequence.end(), size_t(counts[n]), int(n));
            // Fisher-Yates shuffle with the feeder's stream: a mixture enters well mixed.
            StepRandom rng(seed, FEEDER_STREAM, uint64_t(1) << 62);
            for (size_t n = mSequence.size(); n > 1; --n) std::swap(mSequence[n - 1], mSequence[rng.below(uint32_t(n))]);
            mTotal = long(mSequence.size());
        } else {
            mTotal = LONG_MAX; // until the fill height
        }
    }

    long total() const { return mTotal; }

    /// @return the kind of pellet number n (0-based)
    int kindOf(long n) const
    {
        if (!mSequence.empty()) return mSequence[size_t(n)];
        StepRandom rng(mSeed, FEEDER_STREAM, (uint64_t(1) << 61) + uint64_t(n));
        double u = rng.uniform(), acc = 0;
        for (size_t k = 0; k < mPop.kinds.size(); ++k) {
            acc += mPop.kinds[k].fraction;
            if (u < acc) return int(k);
        }
        return int(mPop.kinds.size()) - 1;
    }

private:
    const Population& mPop;
    uint64_t mSeed;
    std::vector<int> mSequence;
    long mTotal = 0;
};

class Engine {
public:
    Engine(const Bed& bed, const PackOptions& opt)
        : mBed(bed), mOpt(opt), mParams(bed.packing), mH(bed.voxelSize), mD(bed.pelletDiameter()),
          mFeedRate(effectiveFeedRate(bed.packing, bed.voxelSize)),
          mModel(makeMotionModel(bed.packing.mode)), mPlan(bed.population, bed.packing.seed),
          mOcc(makeOccupancy(*bed.container, bed.voxelSize))
    {
        if (bed.population.kinds.empty()) throw PackError("bed has no pellet kinds to feed");
        rasteriseContainer();
    }

    PackResult run();

private:
    static Occupancy makeOccupancy(const Container& c, double h)
    {
        const Bounds b = c.bounds();
        const int32_t i0 = int32_t(std::floor(b.min.x() / h)), i1 = int32_t(std::ceil(b.max.x() / h)) - 1;
        const int32_t j0 = int32_t(std::floor(b.min.y() / h)), j1 = int32_t(std::ceil(b.max.y() / h)) - 1;
        const int32_t k0 = int32_t(std::floor(b.min.z() / h)), k1 = int32_t(std::ceil(c.height() / h)) - 1;
        return Occupancy(i0, j0, i1 - i0 + 1, j1 - j0 + 1, k0, k1);
    }

    void rasteriseContainer()
    {
        std::vector<Span> runs;
        const int n = mOcc.k1() - mOcc.k0() + 1;
        for (int32_t i = mOcc.i0(); i < mOcc.i0() + mOcc.ni(); ++i) {
            for (int32_t j = mOcc.j0(); j < mOcc.j0() + mOcc.nj(); ++j) {
                runs.clear();
                mBed.container->obstacleRuns(voxelCentre(i, mH), voxelCentre(j, mH), voxelCentre(mOcc.k0(), mH), mH, n, runs);
                for (const Span& s : runs) mOcc.set(i, j, s.z0 + mOcc.k0(), s.z1 + mOcc.k0());
            }
        }
    }

    /// Add a pellet with solid @a s (relative) at @a at, if the place is free.
    bool place(int kind, const Quatd& rotation, const VoxelSet& s, const Ijk& at);
    void placeStartPellets();
    void playTurns(int64_t step);
    void commit(int64_t step);
    void settle();
    void feed(int64_t step);
    double fillLevel() const;
    PackProgress progress(int64_t step) const;
    bool allSettled() const;
    bool topUp(int64_t step);

    const Bed& mBed;
    PackOptions mOpt;
    const PackParams& mParams;
    double mH;
    double mD;
    double mFeedRate; ///< pellets per 100 steps at this voxel size
    std::unique_ptr<MotionModel> mModel;
    FeedPlan mPlan;
    Occupancy mOcc;

    std::vector<PelletState> mPellets;
    std::vector<Proposal> mProposals; ///< one per pellet, reused
    std::vector<size_t> mMobile;      ///< indices of pellets that take turns this step
    bool mFeeding = true;
    int64_t mFeedFrom = 0;  ///< step from which the feed rate counts (a top-up restarts it)
    long mFedAtResume = 0;  ///< pellets fed when it did
    long mTarget = 0;
    // The pellet waiting to enter.
    bool mPending = false;
    Quatd mPendingRotation;
    VoxelSet mPendingSolid;
    int mPendingKind = 0;
    int64_t mPendingSince = 0;
    bool mFeedBlocked = false;
    double mBedTop = 0;
    double mFillLevel = 0; ///< last fillLevel() (feed.fill_height runs)
    int32_t mSurfaceK = INT32_MIN; ///< highest voxel of a pellet that has touched something
    PackResult mResult;
};

void Engine::playTurns(int64_t step)
{
    auto work = [&](size_t m) {
        PelletState& st = mPellets[mMobile[m]];
        Proposal& p = mProposals[mMobile[m]];
        p.anchor = st.anchor;
        p.rotation = st.rotation;
        p.rotated = false;
        p.touched = false;
        StepRandom rng(mParams.seed, uint32_t(st.id), uint64_t(step));
        EngineTurn turn(mOcc, st, p, rng, mParams, mH);
        if (st.status == PelletStatus::Falling) {
            // Free fall: straight down one voxel per step until the first contact.
            if (!turn.tryMove(2, -1, nullptr)) p.touched = true;
            return;
        }
        mModel->turn(turn);
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, mMobile.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t m = r.begin(); m != r.end(); ++m) work(m);
    });
}

void Engine::commit(int64_t)
{
    // In id order. A proposal was checked against the state at the start of the step, so
    // it can only collide with the new voxels of pellets committed before it in this
    // step: check it against those whose boxes touch its own, and reject it on overlap.
    std::vector<std::pair<Box, size_t>> moved;
    for (size_t idx : mMobile) {
        PelletState& st = mPellets[idx];
        Proposal& p = mProposals[idx];
        ++mResult.turns;
        mResult.rotationsTried += p.rotationsTried;
        mResult.rotationsDone += p.rotationsDone;
        p.rotationsTried = p.rotationsDone = 0;
        if (p.touched && st.status == PelletStatus::Falling) {
            st.status = PelletStatus::Mobile;
            st.refK = st.anchor.k;
            st.still = 0;
        }
        const bool changed = p.rotated || !sameIjk(p.anchor, st.anchor);
        if (!changed) continue;
        const VoxelSet& next = p.rotated ? p.solid : st.solid;
        const Box box = boxOf(next, p.anchor);
        bool conflict = false;
        for (const auto& [b, other] : moved) {
            if (!b.intersects(box)) continue;
            const PelletState& q = mPellets[other];
            const Ijk d{p.anchor.i - q.anchor.i, p.anchor.j - q.anchor.j, p.anchor.k - q.anchor.k};
            if (next.overlapCount(q.solid, d.i, d.j, d.k) != 0) {
                conflict = true;
                break;
            }
        }
        if (conflict) {
            ++mResult.commitConflicts;
            continue;
        }
        detail::moveSet(mOcc, st.solid, st.anchor, next, p.anchor);
        st.anchor = p.anchor;
        if (p.rotated) {
            std::swap(st.solid, p.solid);
            st.rotation = p.rotation;
        }
        moved.push_back({box, idx});
    }
}

void Engine::settle()
{
    // At rest: the pellet has stopped sinking. Over the last settle_steps turns its COM
    // has come no lower than settle_distance voxels below the lowest height it had when
    // the window began. Hops (p_r > 0), rocking between digital orientations and
    // sideways shuffles at the same height do not restart the window (docs/engine.md).
    double top = mBedTop;
    for (size_t idx : mMobile) {
        PelletState& st = mPellets[idx];
        if (st.status == PelletStatus::Falling) continue;
        mSurfaceK = std::max(mSurfaceK, st.anchor.k + st.solid.kMax());
        if (double(st.refK - st.anchor.k) > mParams.settleDistance) {
            st.refK = st.anchor.k;
            st.still = 0;
        } else {
            ++st.still;
        }
        st.status = st.still >= mParams.settleSteps ? PelletStatus::AtRest : PelletStatus::Mobile;
        if (st.status == PelletStatus::AtRest) top = std::max(top, voxelCentre(st.anchor.k, mH));
    }
    mBedTop = top;
    // Lock resting pellets buried deeper than the lock depth: they never move again. As
    // the resin of the experiments fixed whole settled layers, a pellet locks only when
    // every unlocked pellet touching its box is at rest too (so no locked pellet is left
    // hanging over a neighbour that still sinks).
    const double lockBelow = mBedTop - mParams.lockDepth * mD;
    std::vector<size_t> lock;
    for (size_t idx : mMobile) {
        const PelletState& st = mPellets[idx];
        if (st.status != PelletStatus::AtRest || voxelCentre(st.anchor.k, mH) >= lockBelow) continue;
        const Box box = boxOf(st.solid, st.anchor);
        bool settled = true;
        for (size_t other : mMobile) {
            const PelletState& q = mPellets[other];
            if (other == idx || q.status == PelletStatus::AtRest || q.status == PelletStatus::Locked) continue;
            if (boxOf(q.solid, q.anchor).intersects(box)) {
                settled = false;
                break;
            }
        }
        if (settled) lock.push_back(idx);
    }
    for (size_t idx : lock) mPellets[idx].status = PelletStatus::Locked;
}

void Engine::feed(int64_t step)
{
    if (mFeeding && mBed.population.fillHeight > 0 && step % FILL_CHECK_STEPS == 0 &&
        (mFillLevel = fillLevel()) >= mBed.population.fillHeight) {
        mFeeding = false;
        mPending = false;
    }
    const long fed = long(mPellets.size());
    if (!mFeeding || fed >= mTarget) {
        mFeeding = mFeeding && fed < mTarget;
        return;
    }
    // Feed rate (effectiveFeedRate): pellet n (0-based) may enter from step ceil(100 n / rate); after a top-up
    // began, counted from that step and that pellet.
    const long due = std::min(mTarget, mFedAtResume + long(std::floor(mFeedRate * double(step - mFeedFrom) / 100.0 + 1e-9)) + 1);
    if (!mPending && fed < due) {
        const long n = fed;
        mPendingKind = mPlan.kindOf(n);
        StepRandom rng(mParams.seed, FEEDER_STREAM, uint64_t(n));
        mPendingRotation = rng.rotation();
        Pose pose;
        pose.com = Vec3d(voxelCentre(0, mH), voxelCentre(0, mH), voxelCentre(0, mH));
        pose.rotation = mPendingRotation;
        voxelizeInto(mPendingSolid, *mBed.population.kinds[size_t(mPendingKind)].shape, pose, mH);
        mPending = true;
        mPendingSince = step;
    }
    if (!mPending) return;

    // A random free position in the hopper orifice, drop height above the bed surface.
    const VoxelSet& s = mPendingSolid;
    const int32_t halfI = std::max(-s.i0(), s.i0() + s.ni() - 1), halfJ = std::max(-s.j0(), s.j0() + s.nj() - 1);
    const double reach = (std::max(halfI, halfJ) + 1) * mH;
    const double radius = std::max(0.0, mParams.orificeRatio * mBed.container->innerRadius() - reach);
    const int32_t surface = mSurfaceK == INT32_MIN ? -1 : mSurfaceK;
    int32_t k = surface + 1 + int32_t(std::ceil(mParams.dropHeight * mD / mH)) - s.kMin();
    k = std::min(k, mOcc.k1() - s.kMax());
    StepRandom rng(mParams.seed, FEEDER_STREAM, (uint64_t(1) << 40) + uint64_t(step));
    for (int attempt = 0; attempt < SPAWN_ATTEMPTS; ++attempt) {
        const double rr = radius * std::sqrt(rng.uniform()), phi = 2 * M_PI * rng.uniform();
        const Ijk at{int32_t(std::floor(rr * std::cos(phi) / mH)), int32_t(std::floor(rr * std::sin(phi) / mH)), k};
        if (!place(mPendingKind, mPendingRotation, s, at)) continue;
        mPending = false;
        return;
    }
    if (step - mPendingSince > mParams.feedBlockLimit) mFeedBlocked = true;
}

/// The bed surface for feed.fill_height: the median, over the free cross-section in cells
/// of about d/4, of the top of the pellets that have landed (a cell no pellet covers counts
/// at the base). One pellet standing on others does not stop the feed; the median is the
/// level that half the cross-section has reached (docs/engine.md).
double Engine::fillLevel() const
{
    const int32_t cell = std::max<int32_t>(1, int32_t(std::lround(0.25 * mD / mH)));
    const int32_t nci = (mOcc.ni() + cell - 1) / cell, ncj = (mOcc.nj() + cell - 1) / cell;
    std::vector<int32_t> top(size_t(nci) * size_t(ncj), -1);
    for (const PelletState& st : mPellets) {
        if (st.status == PelletStatus::Falling) continue;
        st.solid.forEachRun([&](int32_t i, int32_t j, int32_t, int32_t z1) {
            const size_t c = size_t((i + st.anchor.i - mOcc.i0()) / cell) * size_t(ncj) +
                             size_t((j + st.anchor.j - mOcc.j0()) / cell);
            top[c] = std::max(top[c], z1 + st.anchor.k);
        });
    }
    const double zMid = 0.5 * mBed.population.fillHeight;
    std::vector<int32_t> inside;
    for (int32_t a = 0; a < nci; ++a)
        for (int32_t b = 0; b < ncj; ++b) {
            const double x = (mOcc.i0() + (a + 0.5) * cell) * mH, y = (mOcc.j0() + (b + 0.5) * cell) * mH;
            if (mBed.container->isInterior(Vec3d(x, y, zMid))) inside.push_back(top[size_t(a) * size_t(ncj) + size_t(b)]);
        }
    if (inside.empty()) return 0;
    auto mid = inside.begin() + std::ptrdiff_t(inside.size() / 2);
    std::nth_element(inside.begin(), mid, inside.end());
    return double(*mid + 1) * mH; // top face of the median cell's highest voxel
}

bool Engine::place(int kind, const Quatd& rotation, const VoxelSet& s, const Ijk& at)
{
    const bool free = detail::probeDifference(mOcc, s, at, nullptr, at, nullptr, at,
                                              [](int32_t, int32_t, int32_t) { return false; });
    if (!free) return false;
    PelletState st;
    st.id = int(mPellets.size()) + 1;
    st.kind = kind;
    st.shape = mBed.population.kinds[size_t(kind)].shape.get();
    st.anchor = at;
    st.rotation = rotation;
    st.solid = s;
    st.maxAngle = mParams.rotationCap * mH / std::max(st.shape->boundingRadius(), mH);
    st.refK = at.k;
    detail::writeSet(mOcc, st.solid, st.anchor, true);
    mPellets.push_back(std::move(st));
    mProposals.emplace_back();
    return true;
}

void Engine::placeStartPellets()
{
    for (size_t n = 0; n < mOpt.startPellets.size(); ++n) {
        const StartPellet& sp = mOpt.startPellets[n];
        if (sp.kind < 0 || size_t(sp.kind) >= mBed.population.kinds.size())
            throw PackError("start pellet " + std::to_string(n + 1) + ": no pellet kind " + std::to_string(sp.kind));
        const Ijk at{int32_t(std::floor(sp.pose.com.x() / mH)), int32_t(std::floor(sp.pose.com.y() / mH)),
                     int32_t(std::floor(sp.pose.com.z() / mH))};
        const Quatd q = sp.pose.rotation.normalized();
        Pose rel;
        rel.com = Vec3d(voxelCentre(0, mH), voxelCentre(0, mH), voxelCentre(0, mH));
        rel.rotation = q;
        VoxelSet s = voxelize(*mBed.population.kinds[size_t(sp.kind)].shape, rel, mH);
        if (!place(sp.kind, q, s, at))
            throw PackError("start pellet " + std::to_string(n + 1) + " overlaps the container or another pellet");
    }
}

bool Engine::allSettled() const
{
    for (const PelletState& st : mPellets)
        if (st.status != PelletStatus::AtRest && st.status != PelletStatus::Locked) return false;
    return true;
}

/// At the end of a run that fed to a fill height: when the settled surface lies more than
/// fill_tolerance pellet diameters below it, resume feeding. @return true when it resumed
bool Engine::topUp(int64_t step)
{
    const Population& pop = mBed.population;
    if (pop.fillHeight <= 0 || mFeeding || long(mPellets.size()) >= mTarget) return false;
    mFillLevel = fillLevel();
    if (mFillLevel >= pop.fillHeight - pop.fillTolerance * mD) return false;
    mFeeding = true;
    mFeedFrom = step + 1;
    mFedAtResume = long(mPellets.size());
    ++mResult.topUps;
    return true;
}

PackProgress Engine::progress(int64_t step) const
{
    PackProgress pr;
    pr.step = step;
    pr.fed = long(mPellets.size());
    pr.target = mTarget == LONG_MAX ? 0 : mTarget;
    for (const PelletState& st : mPellets) {
        pr.atRest += st.status == PelletStatus::AtRest;
        pr.locked += st.status == PelletStatus::Locked;
    }
    pr.bedTop = mBedTop;
    pr.fillHeight = mBed.population.fillHeight;
    pr.fillLevel = mFillLevel;
    return pr;
}

PackResult Engine::run()
{
    const auto start = std::chrono::steady_clock::now();
    mTarget = mPlan.total();
    if (mBed.population.totalCount > 0) mTarget = std::min(mTarget, mBed.population.totalCount);
    const int threads = mOpt.threads > 0 ? mOpt.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    PackObserver* obs = mOpt.observer;
    placeStartPellets();

    int64_t step = 0;
    std::string stopped;
    for (;; ++step) {
        if (obs && obs->interrupted()) {
            stopped = "interrupted";
            break;
        }
        if (step >= mParams.maxSteps) {
            stopped = "max_steps";
            break;
        }
        mMobile.clear();
        for (size_t n = 0; n < mPellets.size(); ++n)
            if (mPellets[n].status != PelletStatus::Locked) mMobile.push_back(n);
        arena.execute([&] { playTurns(step); });
        commit(step);
        settle();
        feed(step);
        if (obs) {
            obs->progress(progress(step + 1));
            if (obs->wantsPoses()) {
                std::vector<PelletRecord> recs;
                std::vector<PelletStatus> status;
                for (const PelletState& st : mPellets) {
                    PelletRecord r;
                    r.id = st.id;
                    r.pose.com = Vec3d(voxelCentre(st.anchor.i, mH), voxelCentre(st.anchor.j, mH), voxelCentre(st.anchor.k, mH));
                    r.pose.rotation = st.rotation;
                    recs.push_back(r);
                    status.push_back(st.status);
                }
                obs->afterStep(step + 1, recs, status);
            }
        }
        if (mFeedBlocked) {
            stopped = "feed_blocked";
            ++step;
            break;
        }
        const bool feedingDone = !mFeeding || long(mPellets.size()) >= mTarget;
        if (feedingDone && !mPending && allSettled() && !topUp(step)) {
            stopped = "complete";
            ++step;
            break;
        }
    }

    // Assemble the result.
    PackResult& res = mResult;
    res.steps = step;
    res.stopped = stopped;
    res.bedTop = mBedTop;
    if (mBed.population.fillHeight > 0) res.fillLevel = fillLevel();
    res.occupancyBytes = mOcc.memoryBytes();
    for (const PelletState& st : mPellets) {
        PelletRecord r;
        r.id = st.id;
        r.kind = mBed.population.kinds[size_t(st.kind)].name;
        r.shape = st.shape->kind();
        r.pose.com = Vec3d(voxelCentre(st.anchor.i, mH), voxelCentre(st.anchor.j, mH), voxelCentre(st.anchor.k, mH));
        r.pose.rotation = st.rotation;
        res.pellets.push_back(r);
        VoxelSet abs = st.solid;
        abs.shift(st.anchor.i, st.anchor.j, st.anchor.k);
        res.solids.push_back(std::move(abs));
        res.status.push_back(st.status);
        res.atRest += st.status == PelletStatus::AtRest;
        res.locked += st.status == PelletStatus::Locked;
    }
    res.fed = long(mPellets.size());
    if (stopped == "complete") {
        res.message = "packed " + std::to_string(res.fed) + " pellets; all at rest or locked after " + std::to_string(step) + " steps";
        if (res.topUps > 0)
            res.message += " (topped up " + std::to_string(res.topUps) + (res.topUps == 1 ? " time" : " times") +
                           ": the bed settled more than feed.fill_tolerance below feed.fill_height)";
    } else if (stopped == "max_steps") {
        res.message = "stopped at max_steps = " + std::to_string(mParams.maxSteps) + " with " + std::to_string(res.fed) +
                      " pellets fed; raise [packing] max_steps to let the bed settle";
    } else if (stopped == "interrupted") {
        res.message = "interrupted after " + std::to_string(step) + " steps with " + std::to_string(res.fed) + " pellets fed";
    } else {
        res.message = "feeding blocked: pellet " + std::to_string(res.fed + 1) + " found no free entry position for " +
                      std::to_string(mParams.feedBlockLimit) + " steps; the container cannot hold the requested pellets "
                      "(fed " + std::to_string(res.fed) + " of " + (mTarget == LONG_MAX ? std::string("until fill height") : std::to_string(mTarget)) +
                      "); use a taller container, fewer pellets or a lower fill height";
    }
    res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(res);
}

} // namespace

PackResult packBed(const Bed& bed, const PackOptions& options)
{
    if (!bed.container) throw PackError("bed has no container");
    Engine engine(bed, options);
    return engine.run();
}

} // namespace vdbpack
