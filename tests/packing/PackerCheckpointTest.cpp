/// @file tests/packing/PackerCheckpointTest.cpp
/// @brief The engine's checkpoints (src/packing/Packer.cpp, PackObserver::checkpoint()):
/// a run resumed from the state of any step ends with the very bed of the run that never
/// stopped, at any thread count; a damaged state or one of another bed is refused. And
/// the bed does not depend on the thread count, more threads than cores included.
#include "packing/PackTestUtil.h"

#include <vdbpack/Error.h>

#include <tbb/global_control.h>

#include <map>
#include <string>

using namespace vdbpack;
using vdbpack::test::smallBed;

namespace {

/// Keeps the engine's state every @a every steps; stops the run at @a stopAt (-1: never).
class KeepStates final : public PackObserver {
public:
    explicit KeepStates(int64_t every, int64_t stopAt = -1) : mEvery(every), mStopAt(stopAt) {}
    bool interrupted() override { return mStep == mStopAt; }
    void progress(const PackProgress& p) override { mStep = p.step; }
    bool checkpointDue(int64_t step, bool stopping) override { return stopping || step % mEvery == 0; }
    void checkpoint(int64_t step, const std::string& state) override { states[step] = state; }

    std::map<int64_t, std::string> states;

private:
    int64_t mEvery, mStopAt, mStep = 0;
};

/// Expect @a b, a run resumed from a checkpoint of @a a's, to have ended as @a a did.
void expectSameRun(const PackResult& a, const PackResult& b, const std::string& what)
{
    ASSERT_EQ(a.pellets.size(), b.pellets.size()) << what;
    for (size_t n = 0; n < a.pellets.size(); ++n) {
        ASSERT_EQ(a.pellets[n].kind, b.pellets[n].kind) << what << ", pellet " << n + 1;
        ASSERT_EQ(a.pellets[n].pose.com, b.pellets[n].pose.com) << what << ", pellet " << n + 1;
        ASSERT_EQ(a.pellets[n].pose.rotation.coeffs(), b.pellets[n].pose.rotation.coeffs()) << what << ", pellet " << n + 1;
        ASSERT_TRUE(a.solids[n] == b.solids[n]) << what << ", pellet " << n + 1;
        ASSERT_EQ(a.status[n], b.status[n]) << what << ", pellet " << n + 1;
    }
    EXPECT_EQ(a.steps, b.steps) << what;
    EXPECT_EQ(a.stopped, b.stopped) << what;
    EXPECT_EQ(a.turns, b.turns) << what;
    EXPECT_EQ(a.rotationsTried, b.rotationsTried) << what;
    EXPECT_EQ(a.rotationsDone, b.rotationsDone) << what;
    EXPECT_EQ(a.commitConflicts, b.commitConflicts) << what;
    EXPECT_EQ(a.topUps, b.topUps) << what;
    EXPECT_EQ(a.fillLevel, b.fillLevel) << what;
    EXPECT_EQ(a.bedTop, b.bedTop) << what;
    EXPECT_EQ(a.stepReplays, b.stepReplays) << what;
    EXPECT_EQ(a.occupancyTopMm, b.occupancyTopMm) << what;
    EXPECT_EQ(a.startNudged, b.startNudged) << what;
    EXPECT_EQ(a.startLifted, b.startLifted) << what;
}

/// Pack @a bed once, keeping its state every @a every steps, then resume from the states
/// nearest 10 %, 50 % and 90 % of the run (and from the last one), alternately on 2 and
/// 1 threads, and expect each to end as the run that never stopped.
void expectResumesToTheSameBed(const Bed& bed, PackOptions opt, int64_t every, const std::string& name)
{
    KeepStates keep(every);
    opt.threads = 1;
    opt.observer = &keep;
    const PackResult whole = packBed(bed, opt);
    ASSERT_GE(keep.states.size(), 3u) << name << ": too few checkpoints in " << whole.steps << " steps";
    std::vector<int64_t> steps;
    for (double f : {0.1, 0.5, 0.9}) {
        auto at = keep.states.lower_bound(int64_t(f * double(whole.steps)));
        steps.push_back(at == keep.states.end() ? keep.states.rbegin()->first : at->first);
    }
    steps.push_back(keep.states.rbegin()->first);
    int threads = 2;
    for (int64_t step : steps) {
        PackOptions again = opt;
        again.observer = nullptr;
        again.startPellets.clear(); // the state holds them
        again.threads = threads;
        again.resumeState = &keep.states.at(step);
        const PackResult resumed = packBed(bed, again);
        EXPECT_EQ(resumed.resumedFromStep, step);
        expectSameRun(whole, resumed, name + " resumed from step " + std::to_string(step) + " on " + std::to_string(threads) +
                                          " threads");
        threads = 3 - threads;
    }
}

} // namespace

TEST(PackerCheckpointTest, CgpRingsResumeToTheSameBed)
{
    const Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 16, 0.5, 24.0, 50.0, PackMode::Cgp, 11);
    expectResumesToTheSameBed(bed, {}, 50, "cgp rings");
}

TEST(PackerCheckpointTest, SleepingMixtureResumesToTheSameBed)
{
    // Two kinds fed in a shuffled order, resting pellets asleep: the feed plan, the pellet
    // waiting to enter and the sleeping state all carry over.
    Bed bed = smallBed(std::make_shared<Sphere>(5.0), 6, 0.5, 24.0, 50.0, PackMode::Cgp, 5);
    PelletKind cylinders;
    cylinders.name = "cylinders";
    cylinders.shape = std::make_shared<Cylinder>(4.0, 5.0);
    cylinders.count = 6;
    bed.population.kinds.push_back(cylinders);
    bed.population.totalCount = 12;
    bed.packing.sleep = true;
    expectResumesToTheSameBed(bed, {}, 40, "sleeping mixture");
}

TEST(PackerCheckpointTest, WalkToAFillHeightWithTopUpsResumesToTheSameBed)
{
    // Fed to a fill height, with top-ups (tolerance 0): the feeder's fill level, its top-up
    // count and the step its rate restarted from carry over.
    Bed bed = smallBed(std::make_shared<Cylinder>(4.0, 4.0), 0, 0.4, 16.0, 60.0, PackMode::Walk);
    bed.population.kinds[0].count = 0;
    bed.population.kinds[0].fraction = 1.0;
    bed.population.totalCount = 0;
    bed.population.fillHeight = 12.0;
    bed.population.fillTolerance = 0.0;
    bed.packing.settleSteps = 300;
    expectResumesToTheSameBed(bed, {}, 100, "walk to a fill height");
}

TEST(PackerCheckpointTest, StartPelletsWithStepReplaysResumeToTheSameBed)
{
    // A bed given as start poses (pack --from), settled with a one-voxel ready margin, so
    // that steps are played again: the start pellets' nudge counts, the ready top and the
    // replay count carry over.
    Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 3, 0.5, 24.0, 300.0, PackMode::Cgp, 3);
    bed.packing.cgp.tapAmplitude = 2.5;
    bed.packing.reboundProbability = 0.9;
    PackOptions opt;
    opt.readyMarginVoxels = 1;
    for (int n = 0; n < 3; ++n) {
        StartPellet sp;
        sp.pose.com = Vec3d(-6.0 + 5.8 * n, 0.5 * n, 2.6);
        opt.startPellets.push_back(sp);
    }
    expectResumesToTheSameBed(bed, opt, 3, "start pellets");
}

TEST(PackerCheckpointTest, AStopWritesACheckpointThatResumesToTheSameBed)
{
    // The state handed over when interrupted() stops the run (SIGTERM in the CLI).
    const Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 12, 0.5, 24.0, 50.0, PackMode::Cgp, 2);
    const PackResult whole = packBed(bed);
    KeepStates stop(1000000, 333);
    PackOptions opt;
    opt.observer = &stop;
    const PackResult stopped = packBed(bed, opt);
    ASSERT_EQ(stopped.stopped, StopReason::Interrupted);
    ASSERT_EQ(stop.states.count(333), 1u) << "no checkpoint at the stop";
    PackOptions again;
    again.resumeState = &stop.states.at(333);
    expectSameRun(whole, packBed(bed, again), "resumed after a stop at step 333");
}

TEST(PackerCheckpointTest, DamagedStateOrAnotherBedsIsRefused)
{
    const Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 6, 0.5, 24.0, 50.0, PackMode::Cgp, 2);
    KeepStates keep(100);
    PackOptions opt;
    opt.observer = &keep;
    packBed(bed, opt);
    ASSERT_FALSE(keep.states.empty());
    const std::string state = keep.states.rbegin()->second;
    auto refusal = [&](const Bed& b, const std::string& s) {
        PackOptions again;
        again.resumeState = &s;
        try {
            packBed(b, again);
        } catch (const PackError& e) {
            return std::string(e.what());
        }
        return std::string("(not refused)");
    };
    EXPECT_NE(refusal(bed, state.substr(0, state.size() / 2)).find("ends early"), std::string::npos);
    EXPECT_NE(refusal(bed, "not a state").find("no engine state"), std::string::npos);
    Bed finer = bed;
    finer.voxelSize = 0.4;
    EXPECT_NE(refusal(finer, state).find("voxel size"), std::string::npos) << refusal(finer, state);
    Bed wider = smallBed(makeRing(5.0, 5.0, 2.0), 6, 0.5, 30.0, 50.0, PackMode::Cgp, 2);
    EXPECT_NE(refusal(wider, state).find("another container"), std::string::npos) << refusal(wider, state);
    Bed otherShape = smallBed(makeRing(5.0, 5.0, 2.5), 6, 0.5, 24.0, 50.0, PackMode::Cgp, 2);
    EXPECT_NE(refusal(otherShape, state).find("shapes differ"), std::string::npos) << refusal(otherShape, state);
}

TEST(PackerCheckpointTest, SameBedOnOneToEightThreads)
{
    // More threads than the machine has cores included: the turns are computed against
    // the state at the start of the step and committed in id order, whatever runs where.
    const Bed bed = smallBed(makeRing(5.0, 5.0, 2.0), 14, 0.5, 24.0, 50.0, PackMode::Cgp, 9);
    PackOptions opt;
    opt.threads = 1;
    const PackResult one = packBed(bed, opt);
    for (int threads : {2, 3, 4, 8}) {
        // As `pack --threads` does: TBB's pool may grow to the threads asked for.
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        opt.threads = threads;
        expectSameRun(one, packBed(bed, opt), std::to_string(threads) + " threads against 1");
    }
}
