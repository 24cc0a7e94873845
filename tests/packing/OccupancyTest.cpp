/// @file tests/packing/OccupancyTest.cpp
/// @brief The engine's occupancy bits and probes against brute-force answers.
#include "packing/Occupancy.h"
#include "packing/Probe.h"

#include <vdbpack/Error.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <tbb/parallel_for.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace vdbpack;
using vdbpack::detail::Occupancy;

TEST(OccupancyTest, RangesAcrossWordsAndChunks)
{
    Occupancy occ(-4, -4, 8, 8, -10, 200);
    std::mt19937 rng(3);
    std::set<std::tuple<int, int, int>> truth;
    for (int n = 0; n < 300; ++n) {
        const int i = int(rng() % 8) - 4, j = int(rng() % 8) - 4;
        const int a = int(rng() % 200) - 10, b = std::min(200, a + int(rng() % 90));
        const bool value = rng() % 3 != 0;
        if (value) occ.set(i, j, a, b);
        else occ.clear(i, j, a, b);
        for (int k = a; k <= b; ++k) {
            if (value) truth.insert({i, j, k});
            else truth.erase({i, j, k});
        }
    }
    for (int n = 0; n < 2000; ++n) {
        const int i = int(rng() % 8) - 4, j = int(rng() % 8) - 4;
        const int a = int(rng() % 200) - 10, b = std::min(200, a + int(rng() % 70));
        bool any = false;
        std::vector<int> expected, got;
        for (int k = a; k <= b; ++k)
            if (truth.count({i, j, k})) {
                any = true;
                expected.push_back(k);
            }
        EXPECT_EQ(occ.any(i, j, a, b), any);
        occ.forEachSet(i, j, a, b, [&](int32_t k) {
            got.push_back(k);
            return true;
        });
        EXPECT_EQ(got, expected);
    }
}

TEST(OccupancyTest, OutsideTheDomainIsOccupied)
{
    Occupancy occ(0, 0, 4, 4, 0, 63);
    EXPECT_FALSE(occ.any(1, 1, 0, 63));
    EXPECT_TRUE(occ.any(4, 1, 10, 10));
    EXPECT_TRUE(occ.any(1, -1, 10, 10));
    EXPECT_TRUE(occ.any(1, 1, 60, 64));
    EXPECT_TRUE(occ.any(1, 1, -1, 3));
}

TEST(OccupancyTest, ProbeDifferenceMatchesBruteForce)
{
    // Pellet A at two anchors; obstacles at random; the probe of (A at a) minus (A at b)
    // must report exactly the occupied voxels of the set difference.
    const double h = 0.5;
    Pose rel;
    rel.com = Vec3d(0.25, 0.25, 0.25);
    rel.rotation = Quatd(Eigen::AngleAxisd(0.7, Vec3d(1, 2, 0.5).normalized()));
    const VoxelSet ring = voxelize(*makeRing(6.0, 6.0, 2.4), rel, h);
    Occupancy occ(-20, -20, 40, 40, -20, 40);
    std::mt19937 rng(5);
    std::set<std::tuple<int, int, int>> obstacles;
    for (int n = 0; n < 600; ++n) {
        const int i = int(rng() % 30) - 15, j = int(rng() % 30) - 15, k = int(rng() % 30) - 15;
        occ.set(i, j, k, k);
        obstacles.insert({i, j, k});
    }
    for (int axis = 0; axis < 3; ++axis) {
        const Ijk b{1, -2, 0};
        const Ijk a = detail::offsetIjk(b, axis, +1);
        std::set<std::tuple<int, int, int>> expected, got;
        for (const auto& [i, j, k] : obstacles)
            if (ring.contains(i - a.i, j - a.j, k - a.k) && !ring.contains(i - b.i, j - b.j, k - b.k)) expected.insert({i, j, k});
        detail::probeDifference(occ, ring, a, &ring, b, nullptr, b, [&](int32_t i, int32_t j, int32_t k) {
            got.insert({i, j, k});
            return true;
        });
        EXPECT_EQ(got, expected) << "axis " << axis;
        EXPECT_FALSE(expected.empty());
    }
    // With the pellet's own start voxels (the ring at s, written into the grid) skipped:
    // the trial (ring at a) minus (ring at b) crosses them, and reports, in probe order,
    // every other occupied voxel of the difference. Probe order: columns i, then j, then z.
    const Ijk s{1, -2, -3};
    detail::writeSet(occ, ring, s, true);
    for (int axis = 0; axis < 3; ++axis) {
        const Ijk b{1, -2, 0};
        const Ijk a = detail::offsetIjk(b, axis, -1);
        std::vector<std::tuple<int, int, int>> expected, got;
        for (int i = -20; i < 20; ++i)
            for (int j = -20; j < 20; ++j)
                for (int k = -20; k <= 40; ++k)
                    if (ring.contains(i - a.i, j - a.j, k - a.k) && !ring.contains(i - b.i, j - b.j, k - b.k) &&
                        !ring.contains(i - s.i, j - s.j, k - s.k) && obstacles.count({i, j, k}))
                        expected.push_back({i, j, k});
        int own = 0;
        for (int i = -20; i < 20; ++i)
            for (int j = -20; j < 20; ++j)
                for (int k = -20; k <= 40; ++k)
                    own += ring.contains(i - a.i, j - a.j, k - a.k) && !ring.contains(i - b.i, j - b.j, k - b.k) &&
                           ring.contains(i - s.i, j - s.j, k - s.k);
        detail::probeDifference(occ, ring, a, &ring, b, &ring, s, [&](int32_t i, int32_t j, int32_t k) {
            got.push_back({i, j, k});
            return true;
        });
        EXPECT_EQ(got, expected) << "axis " << axis << " with the own voxels";
        EXPECT_GT(own, 10) << "axis " << axis; // the trial crosses the own voxels
    }
}

TEST(OccupancyTest, ProbeVerticalMoveVisitsWhatProbeDifferenceVisits)
{
    // The same voxels in the same order, for sets with one run per column, several runs
    // per column (a tilted ring) and touching runs that addColumn() keeps apart.
    const double h = 0.5;
    Pose rel;
    rel.com = Vec3d(0.25, 0.25, 0.25);
    rel.rotation = Quatd(Eigen::AngleAxisd(1.1, Vec3d(1, 0.3, 0).normalized()));
    std::vector<VoxelSet> sets{voxelize(*makeRing(6.0, 6.0, 2.4), rel, h), voxelize(Cylinder(5.0, 3.0), rel, h)};
    VoxelSet touching;
    touching.reset(-2, -2, 4, 4);
    for (int n = 0; n < 16; ++n) {
        const std::vector<Span> runs{{-6, -3}, {-2, 1}, {3, 4}}; // [-6, 1] in two runs, then a gap
        touching.addColumn(runs.data(), runs.data() + (n % 3 == 0 ? 1 : 3));
    }
    touching.finish();
    sets.push_back(touching);
    Occupancy occ(-20, -20, 40, 40, -20, 40);
    std::mt19937 rng(9);
    for (int n = 0; n < 3000; ++n) {
        const int i = int(rng() % 30) - 15, j = int(rng() % 30) - 15, k = int(rng() % 30) - 15;
        occ.set(i, j, k, k);
    }
    for (const VoxelSet& s : sets) {
        const Ijk at{1, -2, 0};
        for (int sign : {-1, +1}) {
            std::vector<std::tuple<int, int, int>> general, vertical;
            detail::probeDifference(occ, s, detail::offsetIjk(at, 2, sign), &s, at, nullptr, at, [&](int32_t i, int32_t j, int32_t k) {
                general.emplace_back(i, j, k);
                return true;
            });
            detail::probeVerticalMove(occ, s, at, sign, nullptr, at, [&](int32_t i, int32_t j, int32_t k) {
                vertical.emplace_back(i, j, k);
                return true;
            });
            EXPECT_EQ(vertical, general) << "sign " << sign;
            EXPECT_FALSE(general.empty());
        }
    }
}

TEST(OccupancyTest, MoveSetLeavesTheSetAtItsNewPlace)
{
    // A body moved in a grid that holds other voxels ends as the body written afresh at
    // its new place, the others untouched: one voxel up and down (touching runs too),
    // sideways, diagonally, further along z, and turned (another set), in both write
    // modes (the second in stripes of columns, as the parallel commits write).
    const double h = 0.5;
    Pose rel;
    rel.com = Vec3d(0.25, 0.25, 0.25);
    rel.rotation = Quatd(Eigen::AngleAxisd(1.1, Vec3d(1, 0.3, 0).normalized()));
    const VoxelSet ring = voxelize(*makeRing(6.0, 6.0, 2.4), rel, h);
    rel.rotation = Quatd(Eigen::AngleAxisd(0.4, Vec3d(0.2, 1, 0).normalized()));
    const VoxelSet turned = voxelize(*makeRing(6.0, 6.0, 2.4), rel, h);
    VoxelSet touching;
    touching.reset(-2, -2, 4, 4);
    for (int n = 0; n < 16; ++n) {
        const std::vector<Span> runs{{-6, -3}, {-2, 1}, {3, 4}, {6, 6}, {7, 9}};
        touching.addColumn(runs.data(), runs.data() + (n % 3 == 0 ? 1 : n % 3 == 1 ? 3 : 5));
    }
    touching.finish();
    struct Move {
        const VoxelSet* from;
        const VoxelSet* to;
        Ijk by;
    };
    const std::vector<Move> moves{{&ring, &ring, {0, 0, -1}}, {&ring, &ring, {0, 0, 1}},
                                  {&touching, &touching, {0, 0, -1}}, {&touching, &touching, {0, 0, 1}},
                                  {&ring, &ring, {1, 0, 0}}, {&ring, &ring, {0, -1, 0}},
                                  {&ring, &ring, {1, -1, -1}}, {&ring, &ring, {0, 0, -3}},
                                  {&touching, &touching, {0, 0, 2}}, {&ring, &turned, {0, 0, -1}}};
    std::mt19937 rng(5);
    std::vector<Ijk> others;
    for (int n = 0; n < 2000; ++n) others.push_back({int(rng() % 40) - 20, int(rng() % 40) - 20, int(rng() % 60) - 20});
    const Ijk at{1, -2, 0};
    for (size_t m = 0; m < moves.size(); ++m) {
        for (const auto mode : {detail::WriteMode::Exclusive, detail::WriteMode::OwnColumns}) {
            const Move& mv = moves[m];
            const Ijk to{at.i + mv.by.i, at.j + mv.by.j, at.k + mv.by.k};
            Occupancy moved(-24, -24, 48, 48, -24, 44), fresh(-24, -24, 48, 48, -24, 44);
            moved.allocateThrough(44);
            // Other bodies' voxels, kept clear of both places of the moving body.
            for (const Ijk& o : others) {
                if (detail::setContains(*mv.from, at, o.i, o.j, o.k) || detail::setContains(*mv.to, to, o.i, o.j, o.k)) continue;
                moved.set(o.i, o.j, o.k, o.k);
                fresh.set(o.i, o.j, o.k, o.k);
            }
            detail::writeSet(moved, *mv.from, at, true);
            if (mode == detail::WriteMode::Exclusive) {
                detail::moveSet(moved, *mv.from, at, *mv.to, to, mode);
            } else {
                // As the parallel commits write it: in stripes of whole columns along i
                // (here 3 wide, the last stripe first), each stripe alone.
                for (int32_t lo = 21; lo >= -24; lo -= 3) detail::moveSet(moved, *mv.from, at, *mv.to, to, mode, lo, lo + 2);
            }
            detail::writeSet(fresh, *mv.to, to, true);
            for (int32_t i = -24; i < 24; ++i)
                for (int32_t j = -24; j < 24; ++j)
                    for (int32_t k = -24; k <= 44; ++k)
                        ASSERT_EQ(moved.any(i, j, k, k), fresh.any(i, j, k, k))
                            << "move " << m << " in stripes " << (mode == detail::WriteMode::OwnColumns) << " at " << i << " " << j << " " << k;
        }
    }
}

TEST(OccupancyTest, AboveTheReadyTopIsOccupied)
{
    Occupancy occ(0, 0, 4, 4, 0, 200);
    occ.setReadyTop(70);
    EXPECT_EQ(occ.readyTop(), 70);
    EXPECT_FALSE(occ.any(1, 1, 0, 70));
    EXPECT_TRUE(occ.any(1, 1, 60, 71));
    std::vector<int> got;
    occ.forEachSet(1, 1, 68, 73, [&](int32_t k) {
        got.push_back(k);
        return true;
    });
    EXPECT_EQ(got, (std::vector<int>{71, 72, 73}));
    occ.setReadyTop(500); // clamped to the domain
    EXPECT_EQ(occ.readyTop(), 200);
    EXPECT_FALSE(occ.any(1, 1, 0, 200));
}

TEST(OccupancyTest, WritesOfOwnColumnsFromManyThreadsEndAsSerialWrites)
{
    // Each task owns one column and sets and clears ranges of it (within a word and across
    // words) while the others write theirs: the columns' words lie side by side in memory.
    constexpr int COLUMNS = 64;
    Occupancy serial(0, 0, 8, 8, 0, 191), owned(0, 0, 8, 8, 0, 191);
    owned.allocateThrough(191);
    auto play = [](Occupancy& occ, int c, bool parallel) {
        for (int round = 0; round < 200; ++round) {
            const int z0 = (c * 37 + round * 11) % 192, len = (c + round) % 90;
            const int z1 = std::min(191, z0 + len);
            const bool value = ((c * 7 + round * 3) % 5) < 3;
            if (parallel) occ.writeAllocated(c / 8, c % 8, z0, z1, value);
            else occ.write(c / 8, c % 8, z0, z1, value);
        }
    };
    for (int c = 0; c < COLUMNS; ++c) play(serial, c, false);
    tbb::parallel_for(0, COLUMNS, [&](int c) { play(owned, c, true); });
    int set = 0;
    for (int c = 0; c < COLUMNS; ++c)
        for (int k = 0; k < 192; ++k) {
            EXPECT_EQ(owned.any(c / 8, c % 8, k, k), serial.any(c / 8, c % 8, k, k)) << c << " " << k;
            set += serial.any(c / 8, c % 8, k, k);
        }
    EXPECT_GT(set, 1000); // the patterns leave much set, and much clear
    EXPECT_LT(set, COLUMNS * 192 - 1000);

    Occupancy unallocated(0, 0, 2, 2, 0, 191);
    unallocated.allocateThrough(63);
    EXPECT_NO_THROW(unallocated.writeAllocated(0, 0, 10, 20, true));
    EXPECT_THROW(unallocated.writeAllocated(0, 0, 60, 70, true), Error);
    EXPECT_NO_THROW(unallocated.writeAllocated(5, 0, 10, 20, true)); // outside the domain: nothing written
    EXPECT_FALSE(unallocated.any(0, 0, 21, 63)); // the range that threw wrote nothing
}

TEST(OccupancyTest, ScanSetVisitsWhatAnyCountsInEitherOrderWithoutNoting)
{
    // scanSet() visits exactly the voxels that any() counts as occupied (set bits, below
    // the domain, above the ready top, outside the columns), nearest first in the order
    // asked, and never notes a read above the ready top; wordOf() answers one word.
    Occupancy occ(0, 0, 3, 3, -5, 200);
    std::mt19937 rng(9);
    for (int n = 0; n < 400; ++n) occ.set(int(rng() % 3), int(rng() % 3), int(rng() % 180) - 5, int(rng() % 180) - 5);
    occ.setReadyTop(150);
    for (int n = 0; n < 3000; ++n) {
        const int i = int(rng() % 5) - 1, j = int(rng() % 3); // i = -1 and 3 lie outside the columns
        const int z0 = int(rng() % 230) - 15, z1 = z0 + int(rng() % 140);
        std::vector<int> expect;
        occ.clearReadAboveReady();
        for (int k = z0; k <= z1; ++k)
            if (occ.any(i, j, k, k)) expect.push_back(k);
        for (const bool down : {false, true}) {
            occ.clearReadAboveReady();
            std::vector<int> got;
            occ.scanSet(i, j, z0, z1, down, [&](int32_t k) {
                got.push_back(k);
                return true;
            });
            if (down) std::reverse(got.begin(), got.end());
            ASSERT_EQ(got, expect) << i << " " << j << " " << z0 << " " << z1 << " down " << down;
            EXPECT_FALSE(occ.readAboveReady());
        }
        uint64_t bits = 0;
        int32_t base = 0;
        if (occ.wordOf(i, j, z0, std::min(z1, z0 + 20), bits, base)) {
            std::vector<int> word;
            for (; bits; bits &= bits - 1) word.push_back(base + __builtin_ctzll(bits));
            std::vector<int> part;
            for (int k : expect)
                if (k <= z0 + 20) part.push_back(k);
            ASSERT_EQ(word, part) << i << " " << j << " " << z0;
        }
    }
    // A scan stopped by f stops.
    int calls = 0;
    EXPECT_FALSE(occ.scanSet(-1, 0, 0, 10, true, [&](int32_t) { return ++calls < 3; }));
    EXPECT_EQ(calls, 3);
}
