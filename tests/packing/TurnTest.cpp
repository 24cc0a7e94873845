/// @file tests/packing/TurnTest.cpp
/// @brief The engine's turn: moves along z found in one pass against the same moves made
/// one at a time by tryMove().
#include "packing/EngineState.h"
#include "packing/Occupancy.h"
#include "packing/Probe.h"
#include "packing/Turn.h"

#include <vdbpack/grid/VoxelSet.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

using namespace vdbpack;
using vdbpack::detail::Occupancy;

namespace {

/// Everything one pellet's turn reads: an occupancy with scattered obstacles, the pellet
/// written at its committed place, and a proposal that may have moved and turned since.
struct Scene {
    Occupancy occ{-30, -30, 60, 60, -12, 100};
    detail::PelletState st;
    detail::Proposal p;
    PackParams params;
};

/// @param lift     the proposal's offset from the committed place (voxels along z)
/// @param turned   the proposal holds another orientation (a rotated solid)
/// @param density  share of the free voxels near the pellet holding an obstacle
std::unique_ptr<Scene> makeScene(const Shape& shape, unsigned seed, int lift, bool turned, double density)
{
    auto sc = std::make_unique<Scene>();
    const double h = 0.5;
    detail::PelletState& st = sc->st;
    st.id = 1;
    st.shape = &shape;
    st.anchor = Ijk{1, -2, 30};
    st.rotation = Quatd(Eigen::AngleAxisd(0.9, Vec3d(1, 0.4, 0.2).normalized()));
    st.solid = voxelize(shape, detail::anchorPose(st.rotation, h), h);
    detail::Proposal& p = sc->p;
    p.anchor = Ijk{st.anchor.i, st.anchor.j, st.anchor.k + lift};
    p.rotation = st.rotation;
    if (turned) {
        p.rotated = true;
        p.rotation = Quatd(Eigen::AngleAxisd(0.3, Vec3d(0.1, 1, 0).normalized())) * st.rotation;
        p.solid = voxelize(shape, detail::anchorPose(p.rotation, h), h);
    }
    const VoxelSet& cur = turned ? p.solid : st.solid;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (int32_t i = -30; i < 30; ++i)
        for (int32_t j = -30; j < 30; ++j)
            for (int32_t k = -12; k <= 60; ++k) {
                if (u(rng) >= density) continue;
                if (detail::setContains(st.solid, st.anchor, i, j, k) || detail::setContains(cur, p.anchor, i, j, k)) continue;
                sc->occ.set(i, j, k, k);
            }
    detail::writeSet(sc->occ, st.solid, st.anchor, true);
    sc->occ.allocateThrough(100);
    // Remembered blockers from earlier trials: obstacles in the pellet's columns a few
    // voxels beyond its ends (which the moves along z reach), and voxels free by now.
    std::vector<Ijk> near;
    cur.forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
        for (int32_t k = z0 - 6; k <= z1 + 6; ++k) {
            const Ijk v{i + p.anchor.i, j + p.anchor.j, k + p.anchor.k};
            if (sc->occ.any(v.i, v.j, v.k, v.k) && !detail::setContains(st.solid, st.anchor, v.i, v.j, v.k)) near.push_back(v);
        }
    });
    for (int n = 0; n < 6; ++n) {
        p.blockers[size_t(n)] = (n % 2 == 0 && !near.empty())
                                    ? near[rng() % near.size()]
                                    : Ijk{int32_t(rng() % 20) - 10, int32_t(rng() % 20) - 12, int32_t(rng() % 40) + 10};
        ++p.blockerCount;
        p.blockerNext = p.blockerCount;
    }
    return sc;
}

std::string blockersOf(const detail::Proposal& p)
{
    std::string s = std::to_string(p.blockerCount) + "/" + std::to_string(p.blockerNext) + ":";
    for (int n = 0; n < p.blockerCount; ++n) {
        const Ijk& b = p.blockers[size_t(n)];
        s += " " + std::to_string(b.i) + "," + std::to_string(b.j) + "," + std::to_string(b.k);
    }
    return s;
}

} // namespace

TEST(TurnTest, MovesAlongZInOnePassEndAsMovesOneAtATime)
{
    // For every case the engine's one-pass moveAlongZ() and the plain sequence of
    // tryMove() calls (TurnContext's own moveAlongZ()) must end alike: the moves made,
    // the anchor, the remembered blockers, the attempts drawn and whether a read reached
    // above the ready top. The cases: up and down, 1 to 12 voxels, a ring (columns with
    // two runs) and a solid cylinder, a proposal at the committed place or lifted above it
    // (so that its way down crosses its own start voxels) or turned, a ready top far above
    // or just above the pellet, with every move attempted or with the rebound draws of a
    // tap's lift, at several densities of obstacles.
    const auto ring = makeRing(8.0, 8.0, 3.2);
    const auto cylinder = std::make_shared<Cylinder>(6.0, 7.0);
    int cases = 0, blockedCases = 0, freeCases = 0, aboveReadyCases = 0;
    for (const Shape* shape : {static_cast<const Shape*>(ring.get()), static_cast<const Shape*>(cylinder.get())})
        for (unsigned seed = 1; seed <= 6; ++seed)
            for (const int lift : {0, 3, -2})
                for (const bool turned : {false, true})
                    for (const double density : {0.002, 0.02}) {
                        const auto base = makeScene(*shape, seed, lift, turned, density);
                        for (const int readyTop : {100, base->p.anchor.k + 14})
                            for (const int sign : {-1, 1})
                                for (const int n : {1, 2, 5, 12})
                                    for (const bool draws : {false, true}) {
                                        auto play = [&](bool onePass, int& attempts, bool& above, std::string& blockers,
                                                        Ijk& anchor) {
                                            Occupancy& occ = base->occ; // a turn only reads it
                                            occ.setReadyTop(readyTop);
                                            occ.clearReadAboveReady();
                                            detail::Proposal p = base->p;
                                            StepRandom rng(7, 1, uint64_t(seed));
                                            StepRandom draw(11, 2, uint64_t(seed * 31 + unsigned(n)));
                                            detail::EngineTurn turn(occ, base->st, p, rng, base->params, 0.5, 1);
                                            attempts = 0;
                                            const std::function<bool()> attempt = [&] {
                                                ++attempts;
                                                return draw.chance(0.6);
                                            };
                                            const std::function<bool()> none;
                                            const int moved = onePass ? turn.moveAlongZ(sign, n, draws ? attempt : none)
                                                                      : turn.TurnContext::moveAlongZ(sign, n, draws ? attempt : none);
                                            above = occ.readAboveReady();
                                            blockers = blockersOf(p);
                                            anchor = p.anchor;
                                            return moved;
                                        };
                                        int attemptsA = 0, attemptsB = 0;
                                        bool aboveA = false, aboveB = false;
                                        std::string blockersA, blockersB;
                                        Ijk anchorA{}, anchorB{};
                                        const int a = play(true, attemptsA, aboveA, blockersA, anchorA);
                                        const int b = play(false, attemptsB, aboveB, blockersB, anchorB);
                                        const std::string what = "seed " + std::to_string(seed) + " lift " + std::to_string(lift) +
                                                                 " turned " + std::to_string(turned) + " density " +
                                                                 std::to_string(density) + " ready " + std::to_string(readyTop) +
                                                                 " sign " + std::to_string(sign) + " n " + std::to_string(n) +
                                                                 " draws " + std::to_string(draws);
                                        ASSERT_EQ(a, b) << what;
                                        ASSERT_TRUE(detail::sameIjk(anchorA, anchorB)) << what;
                                        ASSERT_EQ(blockersA, blockersB) << what;
                                        ASSERT_EQ(attemptsA, attemptsB) << what;
                                        ASSERT_EQ(aboveA, aboveB) << what;
                                        ++cases;
                                        blockedCases += (a < n && !draws);
                                        freeCases += (a == n);
                                        aboveReadyCases += aboveA;
                                    }
                    }
    // The cases reach every outcome: blocked part of the way, free all the way, and
    // blocked by the ready top.
    EXPECT_EQ(cases, 2 * 6 * 3 * 2 * 2 * 2 * 2 * 4 * 2);
    EXPECT_GT(blockedCases, 50);
    EXPECT_GT(freeCases, 50);
    EXPECT_GT(aboveReadyCases, 10);
}
