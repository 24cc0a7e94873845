/// @file tests/packing/MotionModelTest.cpp
/// @brief Motion-model moves on a point pellet in a hand-made lattice, without the engine:
/// the slide trial of cgp.
#include <vdbpack/packing/MotionModel.h>

#include <gtest/gtest.h>

#include <set>
#include <tuple>
#include <vector>

using namespace vdbpack;

namespace {

/// A pellet of one voxel among blocked lattice cells. Every trial is checked against the
/// blocked set; the path of accepted poses is recorded.
class PointContext final : public TurnContext {
public:
    using Cell = std::tuple<int, int, int>;

    explicit PointContext(std::set<Cell> blocked) : mBlocked(std::move(blocked)), mRng(1, 1, 0) {}

    StepRandom& random() override { return mRng; }
    const PackParams& params() const override { return mParams; }
    bool tryMove(int axis, int sign, std::vector<Contact>* contacts) override
    {
        Cell next = mAt;
        (axis == 0 ? std::get<0>(next) : axis == 1 ? std::get<1>(next) : std::get<2>(next)) += sign;
        ++mTrials;
        if (mBlocked.count(next)) {
            if (contacts) contacts->push_back({Vec3d::Zero(), Vec3d::Zero()});
            return false;
        }
        mAt = next;
        mPath.push_back(mAt);
        return true;
    }
    bool tryRotate(const Vec3d&, double) override { return false; }
    void startContactsBelow(std::vector<Contact>& out) override { out.clear(); }
    double maxRotationAngle() const override { return 0; }
    double boundingRadiusVoxels() const override { return 0.5; }

    Cell at() const { return mAt; }
    const std::vector<Cell>& path() const { return mPath; }
    int trials() const { return mTrials; }

private:
    std::set<Cell> mBlocked;
    StepRandom mRng;
    PackParams mParams;
    Cell mAt{0, 0, 0};
    std::vector<Cell> mPath;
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
