/// @file tests/packing/MotionModelTest.cpp
/// @brief The motion models' moves on a point pellet in a hand-made lattice, without the
/// engine: slide trials, lattice moves split vertical first, taps, rotation retries about
/// the blocking voxel, and the step's clock.
#include "packing/Moves.h"

#include <vdbpack/packing/PackParams.h>

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>
#include <vector>

using namespace vdbpack;
using namespace vdbpack::detail;

namespace {

/// A pellet of one voxel among blocked lattice cells (voxel edge 1 mm). Every trial is
/// checked against the blocked set; the path of accepted poses and every rotation trial
/// are recorded. A rotation trial is carried out only when @a rotationBlocker is unset;
/// otherwise it is blocked there.
class PointContext final : public TurnContext {
public:
    using Cell = std::tuple<int, int, int>;
    struct RotationTrial {
        Vec3d axis, pivot;
        double angle;
        int maxRise;
    };

    explicit PointContext(std::set<Cell> blocked, int stepVoxels = 1)
        : mBlocked(std::move(blocked)), mRng(1, 1, 0), mStepVoxels(stepVoxels)
    {
    }

    StepRandom& random() override { return mRng; }
    const PackParams& params() const override { return mParams; }
    double voxelSize() const override { return 1.0; }
    int stepVoxels() const override { return mStepVoxels; }
    double boundingRadiusVoxels() const override { return 4.0; }
    bool tryMove(int axis, int sign, std::vector<Contact>* contacts) override
    {
        Cell next = mAt;
        (axis == 0 ? std::get<0>(next) : axis == 1 ? std::get<1>(next) : std::get<2>(next)) += sign;
        ++mTrials;
        if (mBlocked.count(next)) {
            Vec3d n = Vec3d::Zero();
            n[axis] = -sign;
            if (contacts) contacts->push_back({Vec3d(sign * (axis == 0), sign * (axis == 1), sign * (axis == 2)), n});
            return false;
        }
        mAt = next;
        mPath.push_back(mAt);
        return true;
    }
    bool tryRotate(const Vec3d& axis, double angle, const Vec3d& pivot, int maxRise, Vec3d* blocker) override
    {
        mRotations.push_back({axis, pivot, angle, maxRise});
        if (!mRotationBlocked) return true;
        if (blocker) *blocker = mRotationBlocker;
        return false;
    }
    bool tryTranslate(const Ijk& d) override
    {
        const Cell next{std::get<0>(mAt) + d.i, std::get<1>(mAt) + d.j, std::get<2>(mAt) + d.k};
        ++mTrials;
        if (mBlocked.count(next)) return false;
        mAt = next;
        mPath.push_back(mAt);
        return true;
    }
    void contactsOf(int axis, int sign, std::vector<Contact>& out) override
    {
        out.clear();
        Cell next = mAt;
        (axis == 0 ? std::get<0>(next) : axis == 1 ? std::get<1>(next) : std::get<2>(next)) += sign;
        if (!mBlocked.count(next)) return;
        Vec3d n = Vec3d::Zero();
        n[axis] = -sign;
        out.push_back({-n, n});
    }

    PackParams& mutableParams() { return mParams; }
    void blockRotations(const Vec3d& at)
    {
        mRotationBlocked = true;
        mRotationBlocker = at;
    }
    Cell at() const { return mAt; }
    const std::vector<Cell>& path() const { return mPath; }
    const std::vector<RotationTrial>& rotations() const { return mRotations; }
    int trials() const { return mTrials; }

private:
    std::set<Cell> mBlocked;
    StepRandom mRng;
    PackParams mParams;
    int mStepVoxels;
    Cell mAt{0, 0, 0};
    std::vector<Cell> mPath;
    std::vector<RotationTrial> mRotations;
    bool mRotationBlocked = false;
    Vec3d mRotationBlocker = Vec3d::Zero();
    int mTrials = 0;
};

/// Blocked cells: a floor under the rows y = 0..3 for x = -1..5 (no gravity trial
/// succeeds) plus @a extra.
std::set<PointContext::Cell> floorWith(std::initializer_list<PointContext::Cell> extra)
{
    std::set<PointContext::Cell> s(extra);
    for (int x = -1; x <= 5; ++x)
        for (int y = -1; y <= 4; ++y) s.insert({x, y, -1});
    return s;
}

/// A floor at z = -1 over |x|, |y| <= 20.
std::set<PointContext::Cell> wideFloor()
{
    std::set<PointContext::Cell> s;
    for (int x = -20; x <= 20; ++x)
        for (int y = -20; y <= 20; ++y) s.insert({x, y, -1});
    return s;
}

} // namespace

TEST(SlideTrial, BlockedDiagonalSlideComesBackTheWayItWent)
{
    // Direction 1 is (+1, +1). The pellet goes (1,0) (1,1) (2,1) (2,2) and is stopped at
    // (3,2). Undoing all y steps first would pass through (2,0), which is blocked: the
    // undo must retrace the path and end at the start.
    PointContext ctx(floorWith({{2, 0, 0}, {3, 2, 0}}));
    EXPECT_FALSE(slideTrial(ctx, 1, 8));
    EXPECT_EQ(ctx.at(), PointContext::Cell(0, 0, 0));
    const std::vector<PointContext::Cell> expected{{1, 0, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 0},
                                                   {2, 1, 0}, {1, 1, 0}, {1, 0, 0}, {0, 0, 0}};
    EXPECT_EQ(ctx.path(), expected);
}

TEST(SlideTrial, KeepsTheFirstStepFromWhichThePelletGoesDown)
{
    // A hole in the floor at (3, 0): the slide in +x stops there, one voxel lower.
    std::set<PointContext::Cell> blocked = floorWith({});
    blocked.erase({3, 0, -1});
    PointContext ctx(blocked);
    EXPECT_TRUE(slideTrial(ctx, 0, 8));
    EXPECT_EQ(ctx.at(), PointContext::Cell(3, 0, -1));
}

TEST(SlideTrial, StopsAfterReachSidewaysSteps)
{
    // No way down within reach 3: three steps out (each with its gravity trial), three back.
    PointContext ctx(floorWith({}));
    EXPECT_FALSE(slideTrial(ctx, 0, 3));
    EXPECT_EQ(ctx.at(), PointContext::Cell(0, 0, 0));
    EXPECT_EQ(ctx.trials(), 3 * 2 + 3);
}

TEST(LatticeMove, SplitsEachVoxelVerticalFirst)
{
    // Direction (+1, +1, -1) in open space: z, then x, then y, for each of two voxels.
    PointContext ctx({}, 2);
    const int dir[3] = {1, 1, -1};
    latticeMove(ctx, dir, 2);
    const std::vector<PointContext::Cell> expected{{0, 0, -1}, {1, 0, -1}, {1, 1, -1},
                                                   {1, 1, -2}, {2, 1, -2}, {2, 2, -2}};
    EXPECT_EQ(ctx.path(), expected);
}

TEST(LatticeMove, BlockedComponentIsDroppedAndTheOthersGoOn)
{
    // Down is blocked by the floor: the move slides along x only, and reports the floor
    // as no sideways contact.
    PointContext ctx(wideFloor());
    const int dir[3] = {1, 0, -1};
    std::vector<Contact> side;
    latticeMove(ctx, dir, 3, &side);
    EXPECT_EQ(ctx.at(), PointContext::Cell(3, 0, 0));
    EXPECT_EQ(ctx.trials(), 1 + 3);
    EXPECT_TRUE(side.empty());
}

TEST(LatticeMove, UpwardPartFollowsTheReboundingRule)
{
    PointContext never({});
    never.mutableParams().reboundProbability = 0.0;
    const int up[3] = {0, 0, 1};
    latticeMove(never, up, 5);
    EXPECT_EQ(never.at(), PointContext::Cell(0, 0, 0));
    PointContext always({});
    always.mutableParams().reboundProbability = 1.0;
    latticeMove(always, up, 5);
    EXPECT_EQ(always.at(), PointContext::Cell(0, 0, 5));
}

TEST(VibrationTap, LiftsShiftsAndFallsBackOntoTheFloor)
{
    // Amplitude 4 voxels, every upward step carried out: the pellet rises 4, moves at most
    // 4 sideways, and comes back down onto the floor.
    PointContext ctx(wideFloor());
    ctx.mutableParams().reboundProbability = 1.0;
    ctx.mutableParams().cgp.tapAmplitude = 4.0;
    ctx.mutableParams().cgp.tapRotationProbability = 0.0;
    vibrationTap(ctx);
    const auto [x, y, z] = ctx.at();
    EXPECT_EQ(z, 0);
    EXPECT_LE(std::max(std::abs(x), std::abs(y)), 4);
    ASSERT_GE(ctx.path().size(), 4u);
    EXPECT_EQ(ctx.path()[3], PointContext::Cell(0, 0, 4)) << "the lift comes first, four voxels up";
    EXPECT_TRUE(ctx.rotations().empty());
}

TEST(VibrationTap, NoLiftWithoutRebound)
{
    // p_r = 0: a tap on the floor only shifts the pellet sideways.
    PointContext ctx(wideFloor());
    ctx.mutableParams().reboundProbability = 0.0;
    ctx.mutableParams().cgp.tapAmplitude = 4.0;
    vibrationTap(ctx);
    for (const auto& c : ctx.path()) EXPECT_EQ(std::get<2>(c), 0);
    EXPECT_EQ(ctx.rotations().size(), 1u) << "tap_rotation_probability 1 turns it once";
}

TEST(RotateWithRetries, BlockedTurnIsRetriedAboutTheBlockingVoxel)
{
    PointContext ctx({});
    ctx.mutableParams().reboundProbability = 0.0; // the pivot may not raise the COM
    const Vec3d blocker(3, -1, -2);
    ctx.blockRotations(blocker);
    EXPECT_FALSE(rotateWithRetries(ctx, Vec3d::UnitY(), Vec3d::Zero(), 0.2, TurnContext::ANY_RISE));
    const auto& r = ctx.rotations();
    ASSERT_EQ(r.size(), size_t(2 * (ctx.params().rotationRetries + 1)));
    for (size_t n = 0; n < r.size(); n += 2) {
        const double angle = 0.2 / std::pow(2.0, double(n / 2));
        EXPECT_EQ(r[n].pivot, Vec3d::Zero());
        EXPECT_DOUBLE_EQ(r[n].angle, angle);
        EXPECT_EQ(r[n + 1].pivot, blocker) << "the retry turns about the voxel that blocked";
        EXPECT_DOUBLE_EQ(r[n + 1].angle, angle);
        EXPECT_EQ(r[n + 1].maxRise, 0);
    }
}

TEST(RotateWithRetries, WithoutPivotsOnlyTheAngleIsHalved)
{
    PointContext ctx({});
    ctx.mutableParams().cgp.pivots = false;
    ctx.blockRotations(Vec3d(1, 0, 0));
    EXPECT_FALSE(rotateWithRetries(ctx, Vec3d::UnitX(), Vec3d::Zero(), 0.4, TurnContext::ANY_RISE));
    ASSERT_EQ(ctx.rotations().size(), size_t(ctx.params().rotationRetries + 1));
    for (const auto& t : ctx.rotations()) EXPECT_EQ(t.pivot, Vec3d::Zero());
}

TEST(RotationCap, NoPointSweepsMoreThanTheCap)
{
    // Bounding radius 4 voxels, cap 1 mm at 1 mm voxels: 0.25 rad about the COM; about a
    // pivot 4 voxels away the farthest point is 8 voxels off, so 0.125 rad.
    PointContext ctx({});
    EXPECT_DOUBLE_EQ(capAngle(ctx, 0.0), 0.25);
    EXPECT_DOUBLE_EQ(capAngle(ctx, 4.0), 0.125);
}

TEST(StepClock, AStepFallsStepLengthAtEveryVoxelSize)
{
    PackParams p;
    p.stepLength = 0.5;
    int voxels = 0;
    for (int64_t s = 0; s < 10; ++s) {
        const int n = stepVoxels(p, 0.2, s);
        EXPECT_TRUE(n == 2 || n == 3) << n;
        voxels += n;
    }
    EXPECT_EQ(voxels, 25) << "10 steps of 0.5 mm are 25 voxels of 0.2 mm";
    for (int64_t s = 0; s < 10; ++s) EXPECT_EQ(stepVoxels(p, 0.5, s), 1);
    for (int64_t s = 0; s < 10; ++s) EXPECT_EQ(stepVoxels(p, 0.8, s), 1) << "never less than one voxel";
    p.stepLength = 0; // the paper's clock
    EXPECT_EQ(stepVoxels(p, 0.2, 3), 1);
}

TEST(StepClock, FeedRateIsPerMillimetreOfFall)
{
    PackParams p; // 3 per 100 steps of 0.2 mm
    p.stepLength = 0.5;
    EXPECT_DOUBLE_EQ(effectiveFeedRate(p, 0.2), 7.5);
    EXPECT_DOUBLE_EQ(effectiveFeedRate(p, 0.5), 7.5);
    EXPECT_DOUBLE_EQ(effectiveFeedRate(p, 0.6), 9.0) << "a step falls one 0.6 mm voxel";
    p.stepLength = 0;
    EXPECT_DOUBLE_EQ(effectiveFeedRate(p, 0.2), 3.0);
    p.feedRateVoxel = 0;
    EXPECT_DOUBLE_EQ(effectiveFeedRate(p, 0.4), 3.0);
}
