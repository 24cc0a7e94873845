/// @file tests/grid/GridBuildTest.cpp
/// @brief The OpenVDB grids of a bed (src/grid/GridBuild.cpp): pellet_id from voxel sets,
/// the same on one thread and many, overlaps named, the container's obstacle grid against
/// its runs, and the density grid.
#include <vdbpack/Error.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/grid/Grids.h>

#include "grid/GridTestUtil.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

constexpr double H = 0.25; // mm

} // namespace

TEST(GridBuild, PelletIdGridMatchesVoxelSets)
{
    const std::vector<VoxelSet> sets = {makeBox(-3, -2, -9, 4, 3, 5), makeBall(10, 10, 12, 5), VoxelSet{},
                                        makeHollow(-20, 5), makeBall(-8, -9, -10, 2)};
    std::vector<const VoxelSet*> solids;
    size_t total = 0;
    for (const auto& s : sets) {
        solids.push_back(&s);
        total += s.voxelCount();
    }
    auto grid = buildPelletIdGrid(solids, H);

    EXPECT_EQ(grid->getName(), "pellet_id");
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_UNKNOWN);
    EXPECT_EQ(grid->background(), 0);
    EXPECT_EQ(grid->voxelSize(), openvdb::Vec3d(H));
    EXPECT_TRUE(grid->indexToWorld(openvdb::Coord(2, -3, 7)).eq(openvdb::Vec3d(2.5 * H, -2.5 * H, 7.5 * H)));
    EXPECT_EQ(grid->activeVoxelCount(), total);

    // Every active voxel belongs to the solid its value names...
    std::vector<size_t> perId(sets.size() + 1, 0);
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        ASSERT_TRUE(it.isVoxelValue());
        const int32_t id = *it;
        ASSERT_GE(id, 1);
        ASSERT_LE(id, int32_t(sets.size()));
        const openvdb::Coord c = it.getCoord();
        EXPECT_TRUE(sets[id - 1].contains(c.x(), c.y(), c.z())) << id << " " << c;
        ++perId[id];
    }
    // ...and every solid is complete (ids stay n + 1 even after an empty set).
    for (size_t n = 0; n < sets.size(); ++n) EXPECT_EQ(perId[n + 1], sets[n].voxelCount()) << n;
    EXPECT_EQ(grid->tree().getValue(openvdb::Coord(-20 + 3, 5 + 2, 0)), 0); // the hole of the hollow set
    EXPECT_EQ(grid->tree().getValue(openvdb::Coord(-20, 5, -21)), 4);
}

TEST(GridBuild, PelletIdGridIsDeterministic)
{
    // Many touching pellets that share leaves, built with one thread and with all.
    std::vector<VoxelSet> sets;
    for (int32_t a = 0; a < 12; ++a)
        for (int32_t b = 0; b < 12; ++b)
            for (int32_t c = 0; c < 3; ++c) sets.push_back(makeBall(7 * a, 7 * b + (a % 2) * 3, 7 * c, 3));
    std::vector<const VoxelSet*> solids;
    for (const auto& s : sets) solids.push_back(&s);
    openvdb::Int32Grid::Ptr serial;
    tbb::task_arena one(1);
    one.execute([&] { serial = buildPelletIdGrid(solids, H); });
    auto parallel = buildPelletIdGrid(solids, H);
    expectSameGrid(*serial, *parallel);
}

TEST(GridBuild, OverlapThrowsNamingBothIds)
{
    // Sets 1 and 3 (ids 2 and 4) share one voxel; 0 and 2 have overlapping boxes only.
    const std::vector<VoxelSet> sets = {makeBall(0, 0, 0, 4), makeBox(20, 20, 20, 3, 3, 3),
                                        makeBall(7, 7, 0, 4), makeBox(22, 22, 22, 5, 1, 1),
                                        makeBox(40, 40, 40, 2, 2, 2)};
    ASSERT_EQ(sets[0].overlapCount(sets[2]), 0u);
    std::vector<const VoxelSet*> solids;
    for (const auto& s : sets) solids.push_back(&s);
    try {
        buildPelletIdGrid(solids, H);
        FAIL() << "expected an Error";
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("pellets 2 and 4"), std::string::npos) << msg;
        EXPECT_NE(msg.find("1 voxel"), std::string::npos) << msg;
    }

    // Without the intruder the same solids build.
    solids.erase(solids.begin() + 3);
    EXPECT_NO_THROW(buildPelletIdGrid(solids, H));
}

TEST(GridBuild, ObstacleGridOfColumnMatchesObstacleRuns)
{
    const double h = 0.5;
    const Column column(20, 10, 2, 1.5, {Tube{4, 0, 3}});
    auto grid = buildObstacleGrid(column, h);
    EXPECT_EQ(grid->getName(), "container");
    EXPECT_EQ(grid->transform(), *latticeTransform(h));

    // Sum of the runs over a box a few voxels wider than the bounds.
    const Bounds b = column.bounds();
    const int32_t i0 = int32_t(std::floor(b.min.x() / h)) - 3, i1 = int32_t(std::ceil(b.max.x() / h)) + 3;
    const int32_t k0 = int32_t(std::floor(b.min.z() / h)) - 3, k1 = int32_t(std::ceil(b.max.z() / h)) + 3;
    std::vector<Span> runs;
    size_t total = 0;
    auto acc = grid->getConstAccessor();
    size_t wrong = 0;
    for (int32_t i = i0; i <= i1; ++i) {
        for (int32_t j = i0; j <= i1; ++j) {
            runs.clear();
            column.obstacleRuns(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k0, h), h, k1 - k0 + 1, runs);
            for (const Span& s : runs) {
                total += size_t(s.length());
                for (int32_t k = s.z0; k <= s.z1; ++k)
                    if (!acc.isValueOn(openvdb::Coord(i, j, k0 + k))) ++wrong;
            }
        }
    }
    EXPECT_GT(total, 0u);
    EXPECT_EQ(grid->activeVoxelCount(), total);
    EXPECT_EQ(wrong, 0u);
    // Spot checks: base, wall, tube, free interior.
    auto at = [&](double x, double y, double z) {
        return acc.isValueOn(openvdb::Coord::floor(grid->worldToIndex(openvdb::Vec3d(x, y, z)) + openvdb::Vec3d(0.5)));
    };
    EXPECT_TRUE(at(0.25, 0.25, -0.75));
    EXPECT_TRUE(at(10.75, 0.25, 5.25));
    EXPECT_TRUE(at(4.25, 0.25, 5.25));
    EXPECT_FALSE(at(-4.25, 0.25, 5.25));
}

TEST(GridBuild, ObstacleGridOfFullSizeColumn)
{
    // 103 mm column at 0.2 mm: 521 x 521 x 600 voxels of bounds.
    const double h = 0.2;
    const Column column(103, 115, 0.6, 5);
    const auto start = std::chrono::steady_clock::now();
    auto grid = buildObstacleGrid(column, h);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const Bounds b = column.bounds();
    const int32_t i0 = int32_t(std::floor(b.min.x() / h)) - 2, i1 = int32_t(std::ceil(b.max.x() / h)) + 2;
    const int32_t k0 = int32_t(std::floor(b.min.z() / h)) - 2, k1 = int32_t(std::ceil(b.max.z() / h)) + 2;
    std::vector<Span> runs;
    size_t total = 0;
    for (int32_t i = i0; i <= i1; ++i)
        for (int32_t j = i0; j <= i1; ++j) {
            runs.clear();
            column.obstacleRuns(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k0, h), h, k1 - k0 + 1, runs);
            for (const Span& s : runs) total += size_t(s.length());
        }
    EXPECT_EQ(grid->activeVoxelCount(), total);
    const auto bbox = grid->evalActiveVoxelBoundingBox();
    std::cout << "[ info     ] obstacle grid of a 103 mm column at 0.2 mm: " << bbox.dim() << " voxels box, "
              << grid->activeVoxelCount() << " active, " << grid->tree().leafCount() << " leaves, "
              << grid->tree().activeTileCount() << " tiles, " << grid->memUsage() / 1e6 << " MB, built in "
              << seconds << " s\n";
    RecordProperty("build_seconds", std::to_string(seconds));
}

TEST(GridBuild, DensityGridMatchesPelletIdTopology)
{
    const std::vector<VoxelSet> sets = {makeBall(3, 3, 3, 4), makeHollow(-20, 5)};
    auto ids = buildPelletIdGrid({&sets[0], &sets[1]}, H);
    auto density = buildDensityGrid(*ids);
    EXPECT_EQ(density->getName(), "density");
    EXPECT_EQ(density->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(density->background(), 0.0f);
    EXPECT_EQ(density->transform(), ids->transform());
    EXPECT_TRUE(density->tree().hasSameTopology(ids->tree()));
    EXPECT_EQ(density->activeVoxelCount(), ids->activeVoxelCount());
    for (auto it = density->cbeginValueOn(); it; ++it) ASSERT_EQ(*it, 1.0f);
    EXPECT_EQ(density->tree().getValue(openvdb::Coord(100, 100, 100)), 0.0f);
}
