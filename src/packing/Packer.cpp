/// @file packing/Packer.cpp
/// @brief The packing engine's run loop: turns in parallel, commits in id order, settling,
/// locking, feeding and stopping (docs/engine.md, "One step").
#include <vdbpack/packing/Packer.h>

#include "packing/Commit.h"
#include "packing/EngineState.h"
#include "packing/Feeder.h"
#include "packing/Occupancy.h"
#include "packing/Probe.h"
#include "packing/StateBytes.h"
#include "packing/Turn.h"

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/packing/MotionModel.h>
#include <vdbpack/packing/Random.h>

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>

namespace vdbpack {

const char* toString(StopReason reason)
{
    switch (reason) {
    case StopReason::Complete: return "complete";
    case StopReason::MaxSteps: return "max_steps";
    case StopReason::Interrupted: return "interrupted";
    case StopReason::FeedBlocked: return "feed_blocked";
    }
    return "complete";
}

namespace {

using detail::Occupancy;
using detail::PelletState;
using detail::Proposal;

Occupancy makeOccupancy(const Container& c, double h)
{
    const Bounds b = c.bounds();
    // Every voxel that meets the bounds: from the one holding the low corner to the last
    // one that starts below the high corner.
    const Ijk lo = indexFromWorld(b.min, h);
    const int32_t i0 = lo.i, i1 = int32_t(std::ceil(b.max.x() / h)) - 1;
    const int32_t j0 = lo.j, j1 = int32_t(std::ceil(b.max.y() / h)) - 1;
    const int32_t k0 = lo.k, k1 = int32_t(std::ceil(c.height() / h)) - 1;
    return Occupancy(i0, j0, i1 - i0 + 1, j1 - j0 + 1, k0, k1);
}

class Engine {
public:
    Engine(const PackInput& bed, const PackOptions& opt)
        : mBed(bed), mOpt(opt), mParams(bed.packing), mH(bed.voxelSize), mD(bed.pelletDiameter()),
          mModel(makeMotionModel(bed.packing.mode)), mOcc(makeOccupancy(*bed.container, bed.voxelSize)),
          mFeeder(bed, mOcc, mD)
    {
        if (bed.population.kinds.empty()) throw PackError("bed has no pellet kinds to feed");
        mReach = opt.readyMarginVoxels > 0 ? opt.readyMarginVoxels : readyMargin();
        mRaise = opt.readyMarginVoxels > 0 ? opt.readyMarginVoxels : 64;
        mOcc.setReadyTop(mOcc.k0() - 1);
        ensureReady(mOcc.k0());
    }

    PackResult run();

private:
    /// Voxels above the highest pellet voxel that the container is written to: about
    /// twice what a pellet can rise in one turn.
    int32_t readyMargin() const;
    /// Write the container into the grid up to at least voxel @a k (docs/engine.md,
    /// "Why a bit grid"): nothing above the ready top is read before it is written.
    void ensureReady(int32_t k);
    /// Add a pellet with solid @a s (relative) at @a at, if the place is free.
    bool place(int kind, const Quatd& rotation, const VoxelSet& s, const Ijk& at);
    /// Keep and put back what of the mobile pellets' proposals a turn reads and changes
    /// (the remembered blockers and the rotation counts), to play a step's turns again.
    void saveBlockers();
    void restoreBlockers();
    void placeStartPellets();
    /// @return the whole state at the start of step @a step (PackObserver::checkpoint())
    std::string saveState(int64_t step) const;
    /// Put the engine in the state saveState() returned. @return its step
    /// @throws PackError when the state is damaged or was saved for another domain,
    ///         voxel size or set of pellet kinds
    int64_t loadState(const std::string& bytes);
    /// The pellets that take turns this step (mMobile): every unlocked one, but with
    /// packing.sleep not those at rest that no moving pellet comes near.
    void collectMobile();
    /// Fill @a out with the reach boxes of the pellets neither at rest nor locked.
    void movingBoxes(std::vector<detail::Box>& out) const;
    /// @return true when @a box touches one of @a boxes
    static bool touchesAny(const detail::Box& box, const std::vector<detail::Box>& boxes);
    void playTurns(int64_t step);
    void settle();
    void lock();
    bool allSettled() const;
    PackProgress progress(int64_t step) const;
    void report(int64_t step);
    void assemble(int64_t steps, StopReason stopped, double seconds);

    const PackInput& mBed;
    PackOptions mOpt;
    const PackParams& mParams;
    double mH;
    double mD; ///< the pellet diameter lengths are counted in (largest d_pv, mm)
    std::unique_ptr<MotionModel> mModel;
    Occupancy mOcc;
    detail::Feeder mFeeder;

    std::vector<PelletState> mPellets;
    std::vector<Proposal> mProposals; ///< one per pellet, reused
    std::vector<size_t> mMobile;      ///< indices of pellets that take turns this step
    detail::CommitCounts mCounts;
    int32_t mReach = 0;               ///< readyMargin()
    int32_t mRaise = 64;              ///< least rise of the ready top (a chunk of the grid)
    std::vector<detail::Proposal> mSaved; ///< saveBlockers(): the remembered blockers and counts, one per mobile pellet
    int64_t mReplays = 0;             ///< steps whose turns were played again (run())
    double mBedTop = 0;
    int32_t mSurfaceK = INT32_MIN;    ///< highest voxel of a pellet that has touched something
    PackResult mResult;
};

int32_t Engine::readyMargin() const
{
    // A pellet's highest voxel rises in one turn by about its taps' lift, a hop of a step
    // and the sweep of a few rotations; the margin takes that twice. It only has to be
    // right most of the time: a turn that reads above the ready top is played again
    // (run()), so the bed never depends on it.
    const double rise = mParams.cgp.tapAmplitude + stepFall(mParams, mH) + 4 * mParams.rotationCap;
    return int32_t(std::ceil(2 * rise / mH)) + 1;
}

void Engine::ensureReady(int32_t k)
{
    const int32_t top = mOcc.readyTop();
    if (k <= top || top >= mOcc.k1()) return;
    // Raise the ready top by at least a chunk of the grid, so that it moves a few times per bed.
    const int32_t to = std::min(mOcc.k1(), std::max(k, top + mRaise));
    // Every line is sampled from the domain's base, as the full column would be, so
    // that each voxel gets the very sample it always had; only the new part is written.
    std::vector<Span> runs;
    const int n = to - mOcc.k0() + 1;
    for (int32_t i = mOcc.i0(); i < mOcc.i0() + mOcc.ni(); ++i) {
        for (int32_t j = mOcc.j0(); j < mOcc.j0() + mOcc.nj(); ++j) {
            runs.clear();
            mBed.container->obstacleRuns(voxelCentre(i, mH), voxelCentre(j, mH), voxelCentre(mOcc.k0(), mH), mH, n, runs);
            for (const Span& s : runs) {
                const int32_t z0 = std::max(s.z0 + mOcc.k0(), top + 1), z1 = s.z1 + mOcc.k0();
                if (z0 <= z1) mOcc.set(i, j, z0, z1);
            }
        }
    }
    mOcc.allocateThrough(to); // commits write in parallel up to the ready top
    mOcc.setReadyTop(to);
}

void Engine::playTurns(int64_t step)
{
    const int stepVoxels = vdbpack::stepVoxels(mParams, mH, step);
    auto work = [&](size_t m) {
        const PelletState& st = mPellets[mMobile[m]];
        Proposal& p = mProposals[mMobile[m]];
        p.anchor = st.anchor;
        p.rotation = st.rotation;
        p.rotated = false;
        p.touched = false;
        StepRandom rng(mParams.seed, uint32_t(st.id), uint64_t(step));
        detail::EngineTurn turn(mOcc, st, p, rng, mParams, mH, stepVoxels);
        if (st.status == PelletStatus::Falling) {
            // Free fall: straight down one step until the first contact.
            if (turn.moveAlongZ(-1, stepVoxels, {}) < stepVoxels) p.touched = true;
            return;
        }
        mModel->turn(turn);
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, mMobile.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t m = r.begin(); m != r.end(); ++m) work(m);
    });
}

void Engine::settle()
{
    // At rest: the pellet has stopped sinking. Over the last settle_steps steps its COM
    // has come no lower than settle_distance below the lowest height it had when the
    // window began. Hops (p_r > 0), rocking between digital orientations and sideways
    // shuffles at the same height do not restart the window (docs/engine.md).
    const double settleVoxels = mParams.settleDistance / mH;
    for (size_t idx : mMobile) {
        PelletState& st = mPellets[idx];
        if (st.status == PelletStatus::Falling) continue;
        mSurfaceK = std::max(mSurfaceK, st.anchor.k + st.solid.kMax());
        if (double(st.refK - st.anchor.k) > settleVoxels) {
            st.refK = st.anchor.k;
            st.still = 0;
        } else {
            ++st.still;
        }
        st.status = st.still >= mParams.settleSteps ? PelletStatus::AtRest : PelletStatus::Mobile;
        if (st.status == PelletStatus::AtRest) mBedTop = std::max(mBedTop, voxelCentre(st.anchor.k, mH));
    }
}

void Engine::collectMobile()
{
    mMobile.clear();
    if (!mParams.sleep) {
        for (size_t n = 0; n < mPellets.size(); ++n)
            if (mPellets[n].status != PelletStatus::Locked) mMobile.push_back(n);
        return;
    }
    // Sleeping (packing.sleep): a pellet at rest sits the step out unless the reach box of
    // a pellet that is not at rest touches its own, the neighbourhood lock() uses.
    thread_local std::vector<detail::Box> awake;
    movingBoxes(awake);
    for (size_t n = 0; n < mPellets.size(); ++n) {
        const PelletState& st = mPellets[n];
        if (st.status == PelletStatus::Locked) continue;
        if (st.status == PelletStatus::AtRest && !touchesAny(detail::reachBoxOf(st), awake)) continue;
        mMobile.push_back(n);
    }
}

void Engine::movingBoxes(std::vector<detail::Box>& out) const
{
    out.clear();
    for (const PelletState& st : mPellets)
        if (st.status != PelletStatus::AtRest && st.status != PelletStatus::Locked) out.push_back(detail::reachBoxOf(st));
}

bool Engine::touchesAny(const detail::Box& box, const std::vector<detail::Box>& boxes)
{
    return std::any_of(boxes.begin(), boxes.end(), [&](const detail::Box& b) { return b.touches(box); });
}

void Engine::lock()
{
    // Lock resting pellets buried deeper than the lock depth: they never move again. As
    // the resin of the experiments fixed whole settled layers, a pellet locks only when
    // every unlocked pellet touching its box is at rest too (so no locked pellet is left
    // hanging over a neighbour that still sinks).
    const double lockBelow = mBedTop - mParams.lockDepth * mD;
    // Every unlocked pellet counts: those of this step's turns, and those asleep
    // (packing.sleep). The boxes of the pellets still moving are gathered once (there are
    // few of them; the resting candidates may be many in a tall bed).
    auto candidate = [&](const PelletState& st) {
        return st.status == PelletStatus::AtRest && voxelCentre(st.anchor.k, mH) < lockBelow;
    };
    if (std::none_of(mPellets.begin(), mPellets.end(), candidate)) return;
    thread_local std::vector<detail::Box> moving;
    movingBoxes(moving);
    std::vector<size_t> lock;
    for (size_t idx = 0; idx < mPellets.size(); ++idx)
        if (candidate(mPellets[idx]) && !touchesAny(detail::reachBoxOf(mPellets[idx]), moving)) lock.push_back(idx);
    for (size_t idx : lock) mPellets[idx].status = PelletStatus::Locked;
}

void Engine::saveBlockers()
{
    mSaved.resize(mMobile.size());
    for (size_t m = 0; m < mMobile.size(); ++m) {
        const detail::Proposal& p = mProposals[mMobile[m]];
        detail::Proposal& q = mSaved[m];
        q.blockers = p.blockers;
        q.blockerCount = p.blockerCount;
        q.blockerNext = p.blockerNext;
        q.rotationsTried = p.rotationsTried;
        q.rotationsDone = p.rotationsDone;
    }
}

void Engine::restoreBlockers()
{
    for (size_t m = 0; m < mMobile.size(); ++m) {
        detail::Proposal& p = mProposals[mMobile[m]];
        const detail::Proposal& q = mSaved[m];
        p.blockers = q.blockers;
        p.blockerCount = q.blockerCount;
        p.blockerNext = q.blockerNext;
        p.rotationsTried = q.rotationsTried;
        p.rotationsDone = q.rotationsDone;
    }
}

bool Engine::place(int kind, const Quatd& rotation, const VoxelSet& s, const Ijk& at)
{
    ensureReady(at.k + s.kMax() + mReach);
    const bool free = detail::probeDifference(mOcc, s, at, nullptr, at, nullptr, at, [](int32_t, int32_t, int32_t) { return false; });
    if (!free) return false;
    PelletState st;
    st.id = int(mPellets.size()) + 1;
    st.kind = kind;
    st.shape = mBed.population.kinds[size_t(kind)].shape.get();
    st.anchor = at;
    st.rotation = rotation;
    st.solid = s;
    st.refK = at.k;
    st.reach = detail::sphereReach(*st.shape, mH);
    detail::writeSet(mOcc, st.solid, st.anchor, true);
    mPellets.push_back(std::move(st));
    mProposals.emplace_back();
    return true;
}

void Engine::placeStartPellets()
{
    const std::vector<StartPellet>& start = mOpt.startPellets;
    // The nudges within the limit, nearest first (ties: the higher, then in index order),
    // and the sideways ones among them for the lifts.
    const int32_t r = int32_t(std::floor(START_NUDGE_MM / mH));
    auto norm2 = [](const Ijk& d) { return d.i * d.i + d.j * d.j + d.k * d.k; };
    std::vector<Ijk> nudges, sideways;
    for (int32_t a = -r; a <= r; ++a)
        for (int32_t b = -r; b <= r; ++b)
            for (int32_t c = -r; c <= r; ++c)
                if (norm2(Ijk{a, b, c}) * mH * mH <= START_NUDGE_MM * START_NUDGE_MM + 1e-9) nudges.push_back(Ijk{a, b, c});
    std::stable_sort(nudges.begin(), nudges.end(), [&](const Ijk& x, const Ijk& y) {
        return norm2(x) < norm2(y) || (norm2(x) == norm2(y) && x.k > y.k);
    });
    std::copy_if(nudges.begin(), nudges.end(), std::back_inserter(sideways), [](const Ijk& d) { return d.k == 0; });
    const int32_t maxLift = int32_t(std::ceil(mD / mH));
    // Lowest first, so that a pellet moved off its neighbours below goes up, not into them.
    std::vector<size_t> order(start.size());
    for (size_t n = 0; n < order.size(); ++n) order[n] = n;
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return start[x].pose.com.z() < start[y].pose.com.z(); });
    for (size_t n : order) {
        const StartPellet& sp = start[n];
        if (sp.kind < 0 || size_t(sp.kind) >= mBed.population.kinds.size())
            throw PackError("start pellet " + std::to_string(n + 1) + ": no pellet kind " + std::to_string(sp.kind));
        const Ijk at{int32_t(std::floor(sp.pose.com.x() / mH)), int32_t(std::floor(sp.pose.com.y() / mH)),
                     int32_t(std::floor(sp.pose.com.z() / mH))};
        const Quatd q = sp.pose.rotation.normalized();
        const VoxelSet s = voxelize(*mBed.population.kinds[size_t(sp.kind)].shape, detail::anchorPose(q, mH), mH);
        auto tryAt = [&](const Ijk& d, int32_t lift) { return place(sp.kind, q, s, Ijk{at.i + d.i, at.j + d.j, at.k + d.k + lift}); };
        const auto nudged = std::find_if(nudges.begin(), nudges.end(), [&](const Ijk& d) { return tryAt(d, 0); });
        if (nudged != nudges.end()) {
            mResult.startNudged += norm2(*nudged) > 0;
            continue;
        }
        int32_t lift = r + 1;
        while (lift <= maxLift && std::none_of(sideways.begin(), sideways.end(), [&](const Ijk& d) { return tryAt(d, lift); })) ++lift;
        if (lift > maxLift)
            throw PackError("start pellet " + std::to_string(n + 1) + " at (" + formatNumber(sp.pose.com.x(), 6) + ", " +
                            formatNumber(sp.pose.com.y(), 6) + ", " + formatNumber(sp.pose.com.z(), 6) +
                            ") mm overlaps the container or another pellet, and no free place lies within " +
                            formatNumber(START_NUDGE_MM) + " mm of it or up to a pellet diameter above it");
        ++mResult.startLifted;
        mResult.startLiftMaxMm = std::max(mResult.startLiftMaxMm, lift * mH);
    }
    // Ids in the order of the start pellets, as they were given.
    std::vector<PelletState> placed(start.size());
    for (size_t m = 0; m < order.size(); ++m) placed[order[m]] = std::move(mPellets[m]);
    for (size_t n = 0; n < placed.size(); ++n) placed[n].id = int(n) + 1;
    mPellets = std::move(placed);
}

namespace {

/// Format of the engine state (saveState()); raise it when the state changes.
constexpr uint32_t ENGINE_STATE_FORMAT = 1;
constexpr uint32_t ENGINE_STATE_MAGIC = 0x53504456; // "VDPS"

void putQuat(detail::StateWriter& out, const Quatd& q)
{
    out.put<double>(q.w());
    out.put<double>(q.x());
    out.put<double>(q.y());
    out.put<double>(q.z());
}

Quatd getQuat(detail::StateReader& in)
{
    const double w = in.get<double>(), x = in.get<double>(), y = in.get<double>(), z = in.get<double>();
    return Quatd(w, x, y, z);
}

} // namespace

std::string Engine::saveState(int64_t step) const
{
    detail::StateWriter out;
    // What the state was saved for: loadState() refuses another domain, lattice or population.
    out.put<uint32_t>(ENGINE_STATE_MAGIC);
    out.put<uint32_t>(ENGINE_STATE_FORMAT);
    out.put<double>(mH);
    for (int32_t v : {mOcc.i0(), mOcc.j0(), mOcc.ni(), mOcc.nj(), mOcc.k0(), mOcc.k1()}) out.put<int32_t>(v);
    out.put<uint64_t>(mBed.population.kinds.size());
    // The run's counters and heights.
    out.put<int64_t>(step);
    out.put<double>(mBedTop);
    out.put<int32_t>(mSurfaceK);
    out.put<int32_t>(mOcc.readyTop());
    out.put<int64_t>(mReplays);
    out.put<int64_t>(mCounts.turns);
    out.put<int64_t>(mCounts.rotationsTried);
    out.put<int64_t>(mCounts.rotationsDone);
    out.put<int64_t>(mCounts.conflicts);
    out.put<int64_t>(mResult.startNudged);
    out.put<int64_t>(mResult.startLifted);
    out.put<double>(mResult.startLiftMaxMm);
    mFeeder.saveState(out);
    // Every pellet: pose, status, settling window, the blockers its turns remember; the
    // voxel count of its solid, to check the solid made again from the pose.
    out.put<uint64_t>(mPellets.size());
    for (size_t n = 0; n < mPellets.size(); ++n) {
        const PelletState& st = mPellets[n];
        const Proposal& p = mProposals[n];
        out.put<int32_t>(st.id);
        out.put<int32_t>(st.kind);
        out.put<Ijk>(st.anchor);
        putQuat(out, st.rotation);
        out.put<int32_t>(int32_t(st.status));
        out.put<int32_t>(st.refK);
        out.put<int32_t>(st.still);
        out.put<uint64_t>(st.solid.voxelCount());
        out.put<int32_t>(p.blockerCount);
        out.put<int32_t>(p.blockerNext);
        for (const Ijk& b : p.blockers) out.put<Ijk>(b);
    }
    out.put<uint32_t>(ENGINE_STATE_MAGIC);
    return std::move(out.bytes());
}

int64_t Engine::loadState(const std::string& bytes)
{
    detail::StateReader in(bytes);
    if (in.get<uint32_t>() != ENGINE_STATE_MAGIC) throw PackError("the checkpoint holds no engine state");
    const uint32_t format = in.get<uint32_t>();
    if (format != ENGINE_STATE_FORMAT)
        throw PackError("the checkpoint's engine state has format " + std::to_string(format) + ", this engine reads format " +
                        std::to_string(ENGINE_STATE_FORMAT));
    const double h = in.get<double>();
    if (h != mH) throw PackError("the checkpoint was taken at voxel size " + formatNumber(h) + " mm, this bed has " + formatNumber(mH) + " mm");
    for (int32_t v : {mOcc.i0(), mOcc.j0(), mOcc.ni(), mOcc.nj(), mOcc.k0(), mOcc.k1()})
        if (in.get<int32_t>() != v) throw PackError("the checkpoint was taken in another container (its voxel domain differs)");
    if (in.get<uint64_t>() != mBed.population.kinds.size()) throw PackError("the checkpoint was taken with another number of pellet kinds");

    const int64_t step = in.get<int64_t>();
    mBedTop = in.get<double>();
    mSurfaceK = in.get<int32_t>();
    const int32_t readyTop = in.get<int32_t>();
    mReplays = in.get<int64_t>();
    mCounts.turns = in.get<int64_t>();
    mCounts.rotationsTried = in.get<int64_t>();
    mCounts.rotationsDone = in.get<int64_t>();
    mCounts.conflicts = in.get<int64_t>();
    mResult.startNudged = long(in.get<int64_t>());
    mResult.startLifted = long(in.get<int64_t>());
    mResult.startLiftMaxMm = in.get<double>();
    mFeeder.loadState(in);
    // The container up to the same ready top: every raise is at least mRaise, so asking
    // for it from the first one lands on it exactly.
    ensureReady(readyTop);
    if (mOcc.readyTop() != readyTop) throw PackError("the checkpoint's ready top " + std::to_string(readyTop) + " cannot be rebuilt");

    const uint64_t count = in.get<uint64_t>();
    if (count > bytes.size()) throw PackError("the checkpoint's pellet count " + std::to_string(count) + " is damaged");
    mPellets.clear();
    mProposals.clear();
    for (uint64_t n = 0; n < count; ++n) {
        PelletState st;
        st.id = in.get<int32_t>();
        st.kind = in.get<int32_t>();
        st.anchor = in.get<Ijk>();
        st.rotation = getQuat(in);
        const int32_t status = in.get<int32_t>();
        st.refK = in.get<int32_t>();
        st.still = in.get<int32_t>();
        const uint64_t voxels = in.get<uint64_t>();
        const std::string which = "the checkpoint's pellet " + std::to_string(n + 1);
        if (st.id != int(n) + 1) throw PackError(which + " has id " + std::to_string(st.id));
        if (st.kind < 0 || size_t(st.kind) >= mBed.population.kinds.size())
            throw PackError(which + " is of kind " + std::to_string(st.kind) + ", which the bed does not have");
        if (status < int32_t(PelletStatus::Falling) || status > int32_t(PelletStatus::Locked))
            throw PackError(which + " has an unknown status " + std::to_string(status));
        st.status = PelletStatus(status);
        st.shape = mBed.population.kinds[size_t(st.kind)].shape.get();
        // The solid as the engine made it: the shape voxelised at the pellet's rotation.
        st.solid = voxelize(*st.shape, detail::anchorPose(st.rotation, mH), mH);
        if (st.solid.voxelCount() != voxels)
            throw PackError(which + " voxelises to " + std::to_string(st.solid.voxelCount()) + " voxels, not the " +
                            std::to_string(voxels) + " it held: the pellet shapes differ from the checkpoint's");
        st.reach = detail::sphereReach(*st.shape, mH);
        Proposal& p = mProposals.emplace_back();
        p.blockerCount = in.get<int32_t>();
        p.blockerNext = in.get<int32_t>();
        for (Ijk& b : p.blockers) b = in.get<Ijk>();
        if (p.blockerCount < 0 || p.blockerCount > int(p.blockers.size()) || p.blockerNext < 0 || p.blockerNext >= int(p.blockers.size()))
            throw PackError(which + " has a damaged blocker list");
        detail::writeSet(mOcc, st.solid, st.anchor, true);
        mPellets.push_back(std::move(st));
    }
    if (in.get<uint32_t>() != ENGINE_STATE_MAGIC || !in.atEnd()) throw PackError("the checkpoint's engine state is damaged (its end mark is missing)");
    return step;
}

bool Engine::allSettled() const
{
    for (const PelletState& st : mPellets)
        if (st.status != PelletStatus::AtRest && st.status != PelletStatus::Locked) return false;
    return true;
}

PackProgress Engine::progress(int64_t step) const
{
    PackProgress pr;
    pr.step = step;
    pr.fed = long(mPellets.size());
    pr.target = mFeeder.target() == LONG_MAX ? 0 : mFeeder.target();
    for (const PelletState& st : mPellets) {
        pr.atRest += st.status == PelletStatus::AtRest;
        pr.locked += st.status == PelletStatus::Locked;
    }
    pr.bedTop = mBedTop;
    pr.fillHeight = mBed.population.fillHeight;
    pr.fillLevel = mFeeder.fillLevel();
    return pr;
}

void Engine::report(int64_t step)
{
    PackObserver* obs = mOpt.observer;
    if (!obs) return;
    obs->progress(progress(step));
    if (!obs->wantsPoses()) return;
    std::vector<PelletRecord> recs;
    std::vector<PelletStatus> status;
    for (const PelletState& st : mPellets) {
        PelletRecord r;
        r.id = st.id;
        r.pose.com = worldFromIndex(st.anchor, mH);
        r.pose.rotation = st.rotation;
        recs.push_back(r);
        status.push_back(st.status);
    }
    obs->afterStep(step, recs, status);
}

PackResult Engine::run()
{
    const auto start = std::chrono::steady_clock::now();
    const int threads = mOpt.threads > 0 ? mOpt.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    int64_t step = 0;
    if (mOpt.resumeState) {
        step = loadState(*mOpt.resumeState);
        mResult.resumedFromStep = step;
    } else {
        placeStartPellets();
    }
    const int64_t firstStep = step;
    const detail::Feeder::PlaceFn placeFn = [this](int kind, const Quatd& q, const VoxelSet& s, const Ijk& at) {
        return place(kind, q, s, at);
    };

    StopReason stopped = StopReason::Complete;
    for (;; ++step) {
        PackObserver* obs = mOpt.observer;
        const bool stopping = obs && obs->interrupted();
        // A checkpoint holds the state between two steps: this step's turns are played
        // from it, whether by this run or by one resumed from it.
        if (obs && (stopping || step > firstStep) && obs->checkpointDue(step, stopping)) obs->checkpoint(step, saveState(step));
        if (stopping) {
            stopped = StopReason::Interrupted;
            break;
        }
        if (step >= mParams.maxSteps) {
            stopped = StopReason::MaxSteps;
            break;
        }
        collectMobile();
        // Every pellet that has touched something lies below mSurfaceK, falling pellets
        // below their entry place (ensured in place()).
        ensureReady(std::max(mSurfaceK, mOcc.k0()) + mReach);
        // A turn that read above the ready top got "occupied" where the full grid may be
        // free: the step's turns are played again against a higher ready top, from the
        // same state (the proposals' remembered blockers restored), so the bed is the one
        // the whole column gives.
        saveBlockers();
        for (;;) {
            mOcc.clearReadAboveReady();
            arena.execute([&] { playTurns(step); });
            if (!mOcc.readAboveReady()) break;
            ++mReplays;
            restoreBlockers();
            ensureReady(mOcc.readyTop() + mRaise);
        }
        arena.execute([&] { detail::commitTurns(mOcc, mPellets, mProposals, mMobile, mCounts); });
        settle();
        lock();
        mFeeder.feed(step, mPellets, mSurfaceK, placeFn);
        report(step + 1);
        if (mFeeder.blocked()) {
            stopped = StopReason::FeedBlocked;
            ++step;
            break;
        }
        if (mFeeder.done(long(mPellets.size())) && allSettled() && !mFeeder.topUp(step, mPellets)) {
            stopped = StopReason::Complete;
            ++step;
            break;
        }
    }
    assemble(step, stopped, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return std::move(mResult);
}

void Engine::assemble(int64_t step, StopReason stopped, double seconds)
{
    PackResult& res = mResult;
    res.steps = step;
    res.stopped = stopped;
    res.bedTop = mBedTop;
    res.turns = mCounts.turns;
    res.rotationsTried = mCounts.rotationsTried;
    res.rotationsDone = mCounts.rotationsDone;
    res.commitConflicts = mCounts.conflicts;
    res.topUps = mFeeder.topUps();
    res.stepReplays = mReplays;
    res.occupancyTopMm = int(std::ceil((mOcc.readyTop() + 1) * mH));
    if (mBed.population.fillHeight > 0) res.fillLevel = mFeeder.measureFillLevel(mPellets);
    res.occupancyBytes = mOcc.memoryBytes();
    for (const PelletState& st : mPellets) {
        PelletRecord r;
        r.id = st.id;
        r.kind = mBed.population.kinds[size_t(st.kind)].name;
        r.shape = st.shape->kind();
        r.pose.com = worldFromIndex(st.anchor, mH);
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
    const long target = mFeeder.target();
    switch (stopped) {
    case StopReason::Complete:
        res.message = "packed " + std::to_string(res.fed) + " pellets; all at rest or locked after " + std::to_string(step) + " steps";
        if (res.topUps > 0)
            res.message += " (topped up " + std::to_string(res.topUps) + (res.topUps == 1 ? " time" : " times") +
                           ": the bed settled more than feed.fill_tolerance below feed.fill_height)";
        break;
    case StopReason::MaxSteps:
        res.message = "stopped at max_steps = " + std::to_string(mParams.maxSteps) + " with " + std::to_string(res.fed) +
                      " pellets fed; raise [packing] max_steps to let the bed settle";
        break;
    case StopReason::Interrupted:
        res.message = "interrupted after " + std::to_string(step) + " steps with " + std::to_string(res.fed) + " pellets fed";
        break;
    case StopReason::FeedBlocked:
        res.message = "feeding blocked: pellet " + std::to_string(res.fed + 1) + " found no free entry position for " +
                      std::to_string(mParams.feedBlockLimit) + " steps; the container cannot hold the requested pellets "
                      "(fed " + std::to_string(res.fed) + " of " +
                      (target == LONG_MAX ? std::string("until fill height") : std::to_string(target)) +
                      "); use a taller container, fewer pellets or a lower fill height";
        break;
    }
    res.wallSeconds = seconds;
}

} // namespace

PackResult packBed(const PackInput& bed, const PackOptions& options)
{
    if (!bed.container) throw PackError("bed has no container");
    Engine engine(bed, options);
    return engine.run();
}

namespace {

constexpr double FILL_SOLID_FRACTION = 0.7; // pellet count estimate from a fill height

} // namespace

double estimateMemoryBytes(const PackInput& bed)
{
    const double h = bed.voxelSize;
    if (!bed.container || h <= 0) return 0;
    // Voxel runs of every pellet: (2 r_b / h)^2 lines of 16 bytes, weighted by fraction.
    const Population& pop = bed.population;
    double perPellet = 0, meanVolume = 0, reach = 0;
    for (const PelletKind& k : pop.kinds) {
        const double across = 2.0 * k.shape->boundingRadius() / h;
        perPellet += k.fraction * across * across * 16.0;
        meanVolume += k.fraction * k.shape->volume();
        reach = std::max(reach, 2.0 * k.shape->boundingRadius());
    }
    double pellets = double(pop.totalCount);
    if (pop.fillHeight > 0 && meanVolume > 0) {
        const double byFill = FILL_SOLID_FRACTION * bed.container->freeArea(0.5 * pop.fillHeight) * pop.fillHeight / meanVolume;
        pellets = pellets > 0 ? std::min(pellets, byFill) : byFill;
    }

    // The occupancy: the container's bounding box at one bit per voxel, up to the height
    // the engine writes the container to (docs/engine.md, "Why a bit grid"): the bed (its
    // fill height, or its pellets at a loose solid fraction of 0.4), the drop height and
    // an entering pellet, with room to spare; the rest of a tall column is never allocated.
    const Bounds box = bed.container->bounds();
    const Vec3d ext = box.max - box.min;
    double zext = ext.z();
    const double area = bed.container->freeArea(0.5 * std::max(pop.fillHeight, 0.0));
    const double bedHeight = pop.fillHeight > 0 ? pop.fillHeight
                             : (pop.totalCount > 0 && area > 0) ? double(pop.totalCount) * meanVolume / (0.4 * area)
                                                                : 0.0;
    if (bedHeight > 0)
        zext = std::min(zext, -box.min.z() + bedHeight + bed.packing.dropHeight * bed.pelletDiameter() + 3 * reach + 128 * h);
    const double bytes = (ext.x() / h) * (ext.y() / h) * (zext / h) / 8.0;
    return bytes + std::ceil(pellets) * perPellet;
}

} // namespace vdbpack
