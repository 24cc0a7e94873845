/// @file packing/Feeder.cpp
/// @brief Feeding: kinds, rate, entry positions, fill level, top-ups (docs/engine.md).
#include "packing/Feeder.h"

#include <vdbpack/packing/Random.h>

#include <algorithm>
#include <cmath>

namespace vdbpack::detail {

namespace {

/// Random stream of the feeder (pellet ids start at 1).
constexpr uint32_t FEEDER_STREAM = 0;
/// Entry positions tried per step for a pellet waiting to enter.
constexpr int SPAWN_ATTEMPTS = 20;
/// Steps between two checks of the fill level (feed.fill_height).
constexpr int64_t FILL_CHECK_STEPS = 10;

} // namespace

FeedPlan::FeedPlan(const Population& pop, uint64_t seed) : mPop(pop), mSeed(seed)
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

int FeedPlan::kindOf(long n) const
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

Feeder::Feeder(const PackInput& bed, const Occupancy& occ, double d)
    : mBed(bed), mOcc(occ), mH(bed.voxelSize), mD(d), mFeedRate(effectiveFeedRate(bed.packing, bed.voxelSize)),
      mPlan(bed.population, bed.packing.seed), mTarget(mPlan.total())
{
    if (bed.population.totalCount > 0) mTarget = std::min(mTarget, bed.population.totalCount);
}

void Feeder::feed(int64_t step, const std::vector<PelletState>& pellets, int32_t surfaceK, const PlaceFn& place)
{
    const PackParams& params = mBed.packing;
    const double fillHeight = mBed.population.fillHeight;
    if (mFeeding && fillHeight > 0 && step % FILL_CHECK_STEPS == 0 && (mFillLevel = measureFillLevel(pellets)) >= fillHeight) {
        mFeeding = false;
        mPending = false;
    }
    const long fed = long(pellets.size());
    if (!mFeeding || fed >= mTarget) {
        mFeeding = mFeeding && fed < mTarget;
        return;
    }
    // Feed rate: pellet n (0-based) may enter from step ceil(100 n / rate); after a top-up
    // began, counted from that step and that pellet.
    const long due = std::min(mTarget, mFedAtResume + long(std::floor(mFeedRate * double(step - mFeedFrom) / 100.0 + 1e-9)) + 1);
    if (!mPending && fed < due) {
        mPendingKind = mPlan.kindOf(fed);
        StepRandom rng(params.seed, FEEDER_STREAM, uint64_t(fed));
        mPendingRotation = rng.rotation();
        const Shape& shape = *mBed.population.kinds[size_t(mPendingKind)].shape;
        voxelizeInto(mPendingSolid, shape, anchorPose(mPendingRotation, mH), mH);
        mPendingReach = sphereReach(shape, mH);
        mPending = true;
        mPendingSince = step;
    }
    if (!mPending) return;

    // A random free position in the hopper orifice, drop height above the bed surface.
    const VoxelSet& s = mPendingSolid;
    const double reach = (std::max(-mPendingReach.lo, mPendingReach.hi) + 1) * mH;
    const double radius = std::max(0.0, params.orificeRatio * mBed.container->innerRadius() - reach);
    const int32_t surface = surfaceK == INT32_MIN ? -1 : surfaceK;
    int32_t k = surface + 1 + int32_t(std::ceil(params.dropHeight * mD / mH)) - s.kMin();
    k = std::min(k, mOcc.k1() - s.kMax());
    StepRandom rng(params.seed, FEEDER_STREAM, (uint64_t(1) << 40) + uint64_t(step));
    for (int attempt = 0; attempt < SPAWN_ATTEMPTS; ++attempt) {
        const double rr = radius * std::sqrt(rng.uniform()), phi = 2 * M_PI * rng.uniform();
        const Ijk at{int32_t(std::floor(rr * std::cos(phi) / mH)), int32_t(std::floor(rr * std::sin(phi) / mH)), k};
        if (!place(mPendingKind, mPendingRotation, s, at)) continue;
        mPending = false;
        return;
    }
    if (step - mPendingSince > params.feedBlockLimit) mBlocked = true;
}

bool Feeder::topUp(int64_t step, const std::vector<PelletState>& pellets)
{
    const Population& pop = mBed.population;
    if (pop.fillHeight <= 0 || mFeeding || long(pellets.size()) >= mTarget) return false;
    mFillLevel = measureFillLevel(pellets);
    if (mFillLevel >= pop.fillHeight - pop.fillTolerance * mD) return false;
    mFeeding = true;
    mFeedFrom = step + 1;
    mFedAtResume = long(pellets.size());
    ++mTopUps;
    return true;
}

void Feeder::saveState(StateWriter& out) const
{
    out.put<uint8_t>(mFeeding);
    out.put<int64_t>(mFeedFrom);
    out.put<int64_t>(mFedAtResume);
    out.put<uint8_t>(mPending);
    out.put<double>(mPendingRotation.w());
    out.put<double>(mPendingRotation.x());
    out.put<double>(mPendingRotation.y());
    out.put<double>(mPendingRotation.z());
    out.put<int32_t>(mPendingKind);
    out.put<int64_t>(mPendingSince);
    out.put<uint8_t>(mBlocked);
    out.put<int32_t>(mTopUps);
    out.put<double>(mFillLevel);
}

void Feeder::loadState(StateReader& in)
{
    mFeeding = in.get<uint8_t>() != 0;
    mFeedFrom = in.get<int64_t>();
    mFedAtResume = long(in.get<int64_t>());
    mPending = in.get<uint8_t>() != 0;
    const double w = in.get<double>(), x = in.get<double>(), y = in.get<double>(), z = in.get<double>();
    mPendingRotation = Quatd(w, x, y, z);
    mPendingKind = in.get<int32_t>();
    mPendingSince = in.get<int64_t>();
    mBlocked = in.get<uint8_t>() != 0;
    mTopUps = in.get<int32_t>();
    mFillLevel = in.get<double>();
    if (mPendingKind < 0 || size_t(mPendingKind) >= mBed.population.kinds.size())
        throw PackError("the checkpoint's pellet waiting to enter is of kind " + std::to_string(mPendingKind) +
                        ", which the bed does not have");
    if (mPending) {
        // The same voxels feed() made for it: the kind's shape at the rotation drawn.
        const Shape& shape = *mBed.population.kinds[size_t(mPendingKind)].shape;
        voxelizeInto(mPendingSolid, shape, anchorPose(mPendingRotation, mH), mH);
        mPendingReach = sphereReach(shape, mH);
    }
}

/// A cell no pellet covers counts at the base. One pellet standing on others does not stop
/// the feed; the median is the level that half the cross-section has reached.
double Feeder::measureFillLevel(const std::vector<PelletState>& pellets) const
{
    const int32_t cell = std::max<int32_t>(1, int32_t(std::lround(0.25 * mD / mH)));
    const int32_t nci = (mOcc.ni() + cell - 1) / cell, ncj = (mOcc.nj() + cell - 1) / cell;
    std::vector<int32_t> top(size_t(nci) * size_t(ncj), -1);
    for (const PelletState& st : pellets) {
        if (st.status == PelletStatus::Falling) continue;
        st.solid.forEachRun([&](int32_t i, int32_t j, int32_t, int32_t z1) {
            const size_t c = size_t((i + st.anchor.i - mOcc.i0()) / cell) * size_t(ncj) + size_t((j + st.anchor.j - mOcc.j0()) / cell);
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

} // namespace vdbpack::detail
