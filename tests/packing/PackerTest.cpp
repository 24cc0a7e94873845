/// @file tests/packing/PackerTest.cpp
/// @brief Engine invariants: no overlap, inside the column, poses reproduce the voxels,
/// gravity, determinism, stopping.
#include "packing/PackTestUtil.h"

#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <map>

using namespace vdbpack;
using vdbpack::test::expectValidBed;
using vdbpack::test::smallBed;

namespace {

struct ShapeCase {
    const char* name;
    ShapePtr (*make)();
};

ShapePtr makeSphere() { return std::make_shared<Sphere>(6.0); }
ShapePtr makeCylinder() { return std::make_shared<Cylinder>(6.0, 6.0); }
ShapePtr makeRingShape() { return makeRing(6.0, 6.0, 2.6); }
ShapePtr makeMulti() { return makeMultiHole(6.0, 6.0, 4, 1.2, 1.6); }
ShapePtr makeTrilobe() { return std::make_shared<LobedExtrudate>(3, 3.0, 6.0); }
ShapePtr makeQuadrilobe() { return std::make_shared<LobedExtrudate>(4, 2.6, 6.0); }
ShapePtr makeMeshPellet()
{
    // A closed cylinder mesh written to a temporary STL and read back through assimp.
    static ShapePtr shape = [] {
        const auto path = std::filesystem::temp_directory_path() / "vdbpack-packer-test-cylinder.stl";
        writeStl(path.string(), makeCylinderMesh(6.0, 5.0, 48), true);
        auto s = std::make_shared<MeshShape>(path.string(), 1.0, 0.15);
        std::filesystem::remove(path);
        return ShapePtr(s);
    }();
    return shape;
}

const ShapeCase SHAPES[] = {{"sphere", makeSphere},   {"cylinder", makeCylinder},   {"ring", makeRingShape},
                            {"multihole", makeMulti}, {"trilobe", makeTrilobe},     {"quadrilobe", makeQuadrilobe},
                            {"mesh", makeMeshPellet}};

class PackerShapeModeTest : public ::testing::TestWithParam<std::tuple<int, PackMode>> {};

} // namespace

TEST_P(PackerShapeModeTest, NoOverlapInsideColumnPosesReproduceVoxels)
{
    const ShapeCase& sc = SHAPES[std::get<0>(GetParam())];
    const PackMode mode = std::get<1>(GetParam());
    Bed bed = smallBed(sc.make(), 14, 0.5, 24.0, 40.0, mode);
    const PackResult res = packBed(bed);
    EXPECT_EQ(res.fed, 14);
    expectValidBed(bed, res);
    // The pellet_id grid of the bed holds exactly the solids (and refuses overlaps).
    std::vector<const VoxelSet*> solids;
    size_t voxels = 0;
    for (const auto& s : res.solids) {
        solids.push_back(&s);
        voxels += s.voxelCount();
    }
    auto grid = buildPelletIdGrid(solids, bed.voxelSize);
    EXPECT_EQ(grid->activeVoxelCount(), voxels);
    // Every pellet rests in the lower part of the column, none hovers at the top.
    for (const auto& p : res.pellets) EXPECT_LT(p.pose.com.z(), 30.0) << sc.name << " pellet " << p.id;
}

INSTANTIATE_TEST_SUITE_P(EveryShapeBothModes, PackerShapeModeTest,
                         ::testing::Combine(::testing::Range(0, int(std::size(SHAPES))),
                                            ::testing::Values(PackMode::Walk, PackMode::Cgp)),
                         [](const auto& info) {
                             return std::string(SHAPES[std::get<0>(info.param)].name) + "_" +
                                    toString(std::get<1>(info.param));
                         });

namespace {

/// Records the first and every later height of each pellet.
class HeightRecorder final : public PackObserver {
public:
    bool wantsPoses() const override { return true; }
    void afterStep(int64_t, const std::vector<PelletRecord>& pellets, const std::vector<PelletStatus>&) override
    {
        for (const auto& p : pellets) {
            auto it = last.find(p.id);
            if (it == last.end()) {
                first[p.id] = p.pose.com.z();
            } else if (p.pose.com.z() > it->second + 1e-9) {
                ++upMoves;
            }
            last[p.id] = p.pose.com.z();
        }
    }
    std::map<int, double> first, last;
    long upMoves = 0;
};

} // namespace

TEST(PackerTest, EveryPelletEndsLowerThanItStarted)
{
    Bed bed = smallBed(std::make_shared<Cylinder>(5.0, 5.0), 10, 0.5, 22.0, 80.0, PackMode::Cgp);
    bed.packing.dropHeight = 4.0; // released well above the bed
    HeightRecorder rec;
    PackOptions opt;
    opt.observer = &rec;
    const PackResult res = packBed(bed, opt);
    ASSERT_EQ(res.stopped, StopReason::Complete);
    ASSERT_EQ(rec.first.size(), 10u);
    for (const auto& p : res.pellets) EXPECT_LT(p.pose.com.z(), rec.first[p.id] - 5.0) << "pellet " << p.id;
    EXPECT_GT(rec.upMoves, 0) << "with rebound probability 0.4 pellets should hop";
}

TEST(PackerTest, NoUpwardMoveWithZeroReboundProbability)
{
    for (PackMode mode : {PackMode::Walk, PackMode::Cgp}) {
        Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 10, 0.5, 22.0, 60.0, mode);
        bed.packing.reboundProbability = 0.0;
        HeightRecorder rec;
        PackOptions opt;
        opt.observer = &rec;
        const PackResult res = packBed(bed, opt);
        EXPECT_EQ(res.fed, 10);
        EXPECT_EQ(rec.upMoves, 0) << toString(mode);
    }
}

TEST(PackerTest, SameSeedSameBedAtAnyThreadCount)
{
    Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 16, 0.5, 24.0, 50.0, PackMode::Cgp, 11);
    const auto dir = std::filesystem::temp_directory_path() / ("vdbpack-det-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto csvOf = [&](int threads, uint64_t seed, const char* name) {
        bed.packing.seed = seed;
        PackOptions opt;
        opt.threads = threads;
        const PackResult res = packBed(bed, opt);
        const std::string path = (dir / name).string();
        writePelletsCsv(path, res.pellets);
        std::ifstream in(path);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string one = csvOf(1, 11, "t1.csv");
    const std::string two = csvOf(2, 11, "t2.csv");
    const std::string other = csvOf(2, 12, "s12.csv");
    std::filesystem::remove_all(dir);
    EXPECT_EQ(one, two) << "pellets.csv differs between 1 and 2 threads";
    EXPECT_NE(one, other) << "different seeds gave the same bed";
}

TEST(PackerTest, SleepingRestingPelletsGiveAValidBedInFewerTurnsAtAnyThreadCount)
{
    Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 24, 0.5, 24.0, 60.0, PackMode::Cgp, 3);
    const PackResult awake = packBed(bed);
    bed.packing.sleep = true;
    PackOptions one, two;
    one.threads = 1;
    two.threads = 2;
    // Counts the moves of pellets that were at rest before the step: a sleeping pellet is
    // woken by a moving neighbour, and then takes its turns (and hops) again.
    struct WokenMoves final : PackObserver {
        bool wantsPoses() const override { return true; }
        void afterStep(int64_t, const std::vector<PelletRecord>& pellets, const std::vector<PelletStatus>& status) override
        {
            for (size_t n = 0; n < pellets.size() && n < last.size(); ++n)
                if (lastStatus[n] == PelletStatus::AtRest && pellets[n].pose.com != last[n]) ++moves;
            last.clear();
            for (const auto& p : pellets) last.push_back(p.pose.com);
            lastStatus = status;
        }
        std::vector<Vec3d> last;
        std::vector<PelletStatus> lastStatus;
        long moves = 0;
    } woken;
    one.observer = &woken;
    const PackResult asleep = packBed(bed, one);
    one.observer = nullptr;
    ASSERT_EQ(asleep.stopped, StopReason::Complete) << asleep.message;
    EXPECT_GT(woken.moves, 0) << "no resting pellet was ever woken";
    expectValidBed(bed, asleep);
    EXPECT_EQ(asleep.atRest + asleep.locked, 24);
    // Resting pellets sit steps out: fewer turns per step than awake, and far fewer than
    // steps x pellets. (Per step, since how many steps a run of 24 pellets takes varies
    // with the seed more than sleeping changes it: seeds 1-8 give 391-538 steps either way.)
    const double awakeRate = double(awake.turns) / double(awake.steps);
    const double asleepRate = double(asleep.turns) / double(asleep.steps);
    EXPECT_LT(asleepRate, 0.95 * awakeRate) << asleep.turns << " turns in " << asleep.steps << " steps against " << awake.turns
                                            << " in " << awake.steps;
    EXPECT_LT(double(asleep.turns), 0.8 * double(asleep.steps) * 24.0);
    // Still one bed whatever the thread count.
    const PackResult asleep2 = packBed(bed, two);
    ASSERT_EQ(asleep2.pellets.size(), asleep.pellets.size());
    EXPECT_EQ(asleep2.turns, asleep.turns);
    for (size_t n = 0; n < asleep.pellets.size(); ++n) {
        EXPECT_EQ(asleep2.pellets[n].pose.com, asleep.pellets[n].pose.com) << "pellet " << n + 1;
        EXPECT_EQ(asleep2.pellets[n].pose.rotation.coeffs(), asleep.pellets[n].pose.rotation.coeffs()) << "pellet " << n + 1;
    }
}

TEST(PackerTest, FeedBlockedStopsWithMessageAndKeepsWhatWasPacked)
{
    // 200 pellets cannot fit in a short narrow column.
    Bed bed = smallBed(std::make_shared<Cylinder>(5.0, 5.0), 200, 0.5, 16.0, 20.0, PackMode::Cgp);
    bed.packing.feedBlockLimit = 300;
    const PackResult res = packBed(bed);
    EXPECT_EQ(res.stopped, StopReason::FeedBlocked);
    EXPECT_NE(res.message.find("no free entry position"), std::string::npos) << res.message;
    EXPECT_GT(res.fed, 3);
    EXPECT_LT(res.fed, 200);
    expectValidBed(bed, res);
}

TEST(PackerTest, MaxStepsStopsTheRun)
{
    Bed bed = smallBed(std::make_shared<Sphere>(5.0), 10, 0.5, 20.0, 40.0, PackMode::Walk);
    bed.packing.maxSteps = 50;
    const PackResult res = packBed(bed);
    EXPECT_EQ(res.stopped, StopReason::MaxSteps);
    EXPECT_EQ(res.steps, 50);
    expectValidBed(bed, res);
}

TEST(PackerTest, FeedRateHoldsAtFeedRateVoxelAndScalesWithTheStepsFall)
{
    PackParams p;
    p.feedRate = 3.0;
    p.feedRateVoxel = 0.2;
    p.stepLength = 0; // the paper's clock: a step falls one voxel
    EXPECT_EQ(effectiveFeedRate(p, 0.2), 3.0); // exactly: the paper's set-up as it was
    EXPECT_DOUBLE_EQ(effectiveFeedRate(p, 0.5), 7.5);
    p.feedRateVoxel = 0;
    EXPECT_EQ(effectiveFeedRate(p, 0.5), 3.0);

    // At 0.5 mm voxels, 1 per 100 steps meant at 0.25 mm is 2 per 100 steps: the same bed
    // as 2 per 100 steps given per step, and twice as many pellets fed by a given step as
    // 1 per 100 steps given per step.
    auto run = [](double rate, double rateVoxel) {
        Bed bed = smallBed(std::make_shared<Sphere>(4.0), 40, 0.5, 40.0, 120.0, PackMode::Walk);
        bed.packing.feedRate = rate;
        bed.packing.feedRateVoxel = rateVoxel;
        bed.packing.maxSteps = 420;
        return packBed(bed);
    };
    const PackResult scaled = run(1.0, 0.25), literal2 = run(2.0, 0), literal1 = run(1.0, 0);
    EXPECT_EQ(scaled.fed, 9); // pellets 0..8 are due by step 420 at 2 per 100
    EXPECT_EQ(literal1.fed, 5);
    ASSERT_EQ(scaled.fed, literal2.fed);
    for (size_t n = 0; n < scaled.pellets.size(); ++n) {
        EXPECT_EQ(scaled.pellets[n].pose.com, literal2.pellets[n].pose.com) << "pellet " << n + 1;
    }
}

namespace {
class StopAfter final : public PackObserver {
public:
    explicit StopAfter(int64_t n) : mN(n) {}
    bool interrupted() override { return mSteps >= mN; }
    void progress(const PackProgress& p) override { mSteps = p.step; }

private:
    int64_t mN, mSteps = 0;
};
} // namespace

TEST(PackerTest, InterruptStopsCleanly)
{
    Bed bed = smallBed(std::make_shared<Sphere>(5.0), 10, 0.5, 20.0, 40.0, PackMode::Cgp);
    StopAfter stop(120);
    PackOptions opt;
    opt.observer = &stop;
    const PackResult res = packBed(bed, opt);
    EXPECT_EQ(res.stopped, StopReason::Interrupted);
    EXPECT_EQ(res.steps, 120);
    EXPECT_GT(res.fed, 0);
    expectValidBed(bed, res);
}

namespace {

/// 4 mm cylinders fed by fill height (12 mm) into a 16 mm column, no count.
Bed fillHeightBed(PackMode mode)
{
    Bed bed = smallBed(std::make_shared<Cylinder>(4.0, 4.0), 0, 0.4, 16.0, 60.0, mode);
    bed.population.kinds[0].count = 0;
    bed.population.kinds[0].fraction = 1.0;
    bed.population.totalCount = 0;
    bed.population.fillHeight = 12.0;
    return bed;
}

} // namespace

TEST(PackerTest, FillHeightStopsFeeding)
{
    Bed bed = fillHeightBed(PackMode::Cgp);
    const PackResult res = packBed(bed);
    EXPECT_EQ(res.stopped, StopReason::Complete);
    // Feeding stopped when the surface (median pellet top) reached the fill height, within
    // about a pellet of it. The bed settles on after that, but never more than
    // fill_tolerance below it: that would have started a top-up. The highest resting
    // centre lies above the surface's midplane.
    const double tolerance = bed.population.fillTolerance * bed.pelletDiameter();
    EXPECT_GE(res.fillLevel, 12.0 - tolerance);
    EXPECT_LT(res.fillLevel, 12.0 + 4.0);
    EXPECT_GT(res.bedTop, 12.0 - 4.0);
    EXPECT_GT(res.fed, 5);
    expectValidBed(bed, res);
}

TEST(PackerTest, FillHeightTopsUpABedThatSettledBelowIt)
{
    // Walk beds stay loose while pellets pour in (they hop with p_r) and settle once the
    // feeding stops. Without top-ups this one ends below the height it was poured to; with
    // a tolerance of 0 feeding resumes until the settled surface reaches the fill height.
    Bed bed = fillHeightBed(PackMode::Walk);
    bed.packing.settleSteps = 300;

    bed.population.fillTolerance = 100.0; // never
    const PackResult once = packBed(bed);
    ASSERT_EQ(once.stopped, StopReason::Complete);
    ASSERT_LT(once.fillLevel, 12.0) << "the scenario must settle below the fill height; fed " << once.fed;
    EXPECT_EQ(once.topUps, 0);

    bed.population.fillTolerance = 0.0;
    const PackResult topped = packBed(bed);
    ASSERT_EQ(topped.stopped, StopReason::Complete);
    EXPECT_GE(topped.topUps, 1);
    EXPECT_GE(topped.fillLevel, 12.0);
    EXPECT_GT(topped.fed, once.fed);
    EXPECT_NE(topped.message.find("topped up"), std::string::npos) << topped.message;
    expectValidBed(bed, topped);
}

TEST(PackerTest, MixtureFeedsEveryKindInItsCount)
{
    Bed bed = smallBed(std::make_shared<Sphere>(5.0), 6, 0.5, 24.0, 50.0, PackMode::Cgp);
    PelletKind rings;
    rings.name = "rings";
    rings.shape = makeRing(5.0, 5.0, 2.0);
    rings.count = 4;
    bed.population.kinds.push_back(rings);
    bed.population.totalCount = 10;
    const PackResult res = packBed(bed);
    std::map<std::string, int> counts;
    for (const auto& p : res.pellets) ++counts[p.kind];
    EXPECT_EQ(counts["sphere"], 6);
    EXPECT_EQ(counts["rings"], 4);
    expectValidBed(bed, res);
}

TEST(PackerTest, TallColumnPacksTheSameBedInLittleMoreMemory)
{
    // The container is written into the occupancy only up to a margin above the bed, so
    // a column ten times taller gives the same bed and allocates about as much.
    Bed shortBed = smallBed(makeRing(5.0, 5.0, 2.0), 16, 0.5, 24.0, 60.0, PackMode::Cgp, 5);
    Bed tallBed = smallBed(makeRing(5.0, 5.0, 2.0), 16, 0.5, 24.0, 600.0, PackMode::Cgp, 5);
    PackOptions opt;
    opt.threads = 2;
    const PackResult a = packBed(shortBed, opt), b = packBed(tallBed, opt);
    ASSERT_EQ(a.pellets.size(), b.pellets.size());
    for (size_t n = 0; n < a.pellets.size(); ++n) {
        EXPECT_EQ(a.pellets[n].pose.com, b.pellets[n].pose.com) << "pellet " << n + 1;
        EXPECT_EQ(a.pellets[n].pose.rotation.coeffs(), b.pellets[n].pose.rotation.coeffs()) << "pellet " << n + 1;
    }
    expectValidBed(tallBed, b);
    EXPECT_EQ(b.stepReplays, 0) << "the automatic margin should hold a pellet's rise";
    EXPECT_LT(b.occupancyTopMm, 150);
    // The whole tall column would be 1200 voxels high: 19 chunks of 64 voxels.
    const double chunk = double(a.occupancyBytes) / std::ceil((60.0 + 1.0) / 0.5 / 64.0);
    EXPECT_LE(double(b.occupancyBytes), 2.0 * double(a.occupancyBytes));
    EXPECT_LT(double(b.occupancyBytes), 0.5 * 19 * chunk);
}

TEST(PackerTest, StepsThatReadAboveTheOccupancyTopArePlayedAgain)
{
    // Three rings start lying on the base and nothing more is fed. With a one-voxel
    // margin their taps reach above the part of the column written into the occupancy;
    // those steps are played again, and the bed is the one of the default margin.
    Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 3, 0.5, 24.0, 300.0, PackMode::Cgp, 3);
    bed.packing.cgp.tapAmplitude = 2.5; // lifts of up to 5 voxels
    bed.packing.reboundProbability = 0.9;
    PackOptions opt;
    opt.threads = 2;
    for (int n = 0; n < 3; ++n) {
        StartPellet sp;
        sp.pose.com = Vec3d(-6.0 + 6.0 * n, 0.5 * n, 2.6); // lying flat on the base
        sp.pose.rotation = Quatd::Identity();
        opt.startPellets.push_back(sp);
    }
    const PackResult a = packBed(bed, opt);
    opt.readyMarginVoxels = 1;
    const PackResult b = packBed(bed, opt);
    EXPECT_GT(b.stepReplays, 0) << "occupancy top " << b.occupancyTopMm << " mm, default " << a.occupancyTopMm << " mm";
    EXPECT_LT(b.occupancyTopMm, a.occupancyTopMm);
    ASSERT_EQ(a.pellets.size(), 3u);
    ASSERT_EQ(a.pellets.size(), b.pellets.size());
    for (size_t n = 0; n < a.pellets.size(); ++n) {
        EXPECT_EQ(a.pellets[n].pose.com, b.pellets[n].pose.com) << "pellet " << n + 1;
        EXPECT_EQ(a.pellets[n].pose.rotation.coeffs(), b.pellets[n].pose.rotation.coeffs()) << "pellet " << n + 1;
    }
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.rotationsTried, b.rotationsTried);
}

TEST(PackerTest, StartPelletsThatOverlapAreMovedToTheNearestFreePlace)
{
    // Two spheres of 6 mm whose centres are 5.8 mm apart, side by side on the floor (as
    // a tool with exact contacts and another rounding might give them): the second placed
    // is moved the least that frees it, within START_NUDGE_MM, and both keep their ids in
    // the order given; one placed inside the other is lifted clear of it.
    Bed bed = smallBed(std::make_shared<Sphere>(6.0), 2, 0.3, 30.0, 40.0, PackMode::Cgp);
    bed.packing.maxSteps = 1;
    PackOptions opt;
    for (double x : {-2.9, 2.9}) {
        StartPellet sp;
        sp.pose.com = Vec3d(x, 0.15, 3.2);
        opt.startPellets.push_back(sp);
    }
    const PackResult res = packBed(bed, opt);
    ASSERT_EQ(res.pellets.size(), 2u);
    EXPECT_EQ(res.startNudged, 1);
    EXPECT_EQ(res.startLifted, 0);
    EXPECT_EQ(res.solids[0].overlapCount(res.solids[1]), 0u);
    EXPECT_LT(res.pellets[0].pose.com.x(), 0.0) << "ids follow the order of the start pellets";
    const double moved = std::abs(res.pellets[1].pose.com.x() - res.pellets[0].pose.com.x());
    EXPECT_GE(moved, 5.8);
    EXPECT_LE(moved, 5.8 + START_NUDGE_MM + 0.3);

    opt.startPellets[1].pose.com = Vec3d(-2.0, 0.15, 3.2); // 0.9 mm from the first: lifted
    const PackResult lifted = packBed(bed, opt);
    EXPECT_EQ(lifted.startLifted, 1);
    EXPECT_GT(lifted.startLiftMaxMm, START_NUDGE_MM);
    EXPECT_EQ(lifted.solids[0].overlapCount(lifted.solids[1]), 0u);
}

