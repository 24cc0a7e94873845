/// @file tests/packing/PackTestUtil.h
/// @brief Small beds built in code for the engine tests, and the invariant checks.
#pragma once

#include <vdbpack/container/Container.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/packing/Packer.h>
#include <vdbpack/shape/AnalyticShapes.h>

#include <gtest/gtest.h>

#include <memory>

namespace vdbpack::test {

/// A bed of @a count pellets of one shape in a column of diameter @a columnD (mm).
inline Bed smallBed(ShapePtr shape, long count, double voxel, double columnD, double height, PackMode mode,
                    uint64_t seed = 7)
{
    Bed bed;
    bed.voxelSize = voxel;
    bed.container = std::make_shared<Column>(columnD, height, 2 * voxel, 2 * voxel);
    PelletKind kind;
    kind.name = shape->kind();
    kind.shape = std::move(shape);
    kind.count = count;
    bed.population.kinds.push_back(kind);
    bed.population.totalCount = count;
    bed.packing.mode = mode;
    bed.packing.seed = seed;
    bed.packing.feedRate = 10;
    bed.packing.feedRateVoxel = 0; // 10 per 100 steps at every voxel size of these tests
    bed.packing.settleSteps = 40;
    bed.packing.maxSteps = 30000;
    return bed;
}

/// Zero-tolerance invariants of a packed bed, counted on the full solids.
inline void expectValidBed(const Bed& bed, const PackResult& res)
{
    const double h = bed.voxelSize;
    ASSERT_EQ(res.pellets.size(), res.solids.size());
    ASSERT_EQ(long(res.pellets.size()), res.fed);
    // No voxel in two pellets: pairwise run intersection on bounding-box neighbours.
    for (size_t a = 0; a < res.solids.size(); ++a)
        for (size_t b = a + 1; b < res.solids.size(); ++b)
            ASSERT_EQ(res.solids[a].overlapCount(res.solids[b]), 0u) << "pellets " << a + 1 << " and " << b + 1 << " overlap";
    for (size_t n = 0; n < res.solids.size(); ++n) {
        // No pellet voxel in the container, and every voxel inside the vessel.
        size_t inWall = 0, outside = 0;
        res.solids[n].forEachRun([&](int32_t i, int32_t j, int32_t z0, int32_t z1) {
            for (int32_t k = z0; k <= z1; ++k) {
                const Vec3d p(voxelCentre(i, h), voxelCentre(j, h), voxelCentre(k, h));
                inWall += bed.container->isObstacle(p);
                outside += !bed.container->isInterior(p) && !bed.container->isObstacle(p);
            }
        });
        EXPECT_EQ(inWall, 0u) << "pellet " << n + 1 << " has voxels in the container";
        EXPECT_EQ(outside, 0u) << "pellet " << n + 1 << " has voxels outside the vessel";
        // The pose re-voxelises to exactly the solid.
        for (const auto& k : bed.population.kinds) {
            if (k.name != res.pellets[n].kind) continue;
            EXPECT_TRUE(voxelize(*k.shape, res.pellets[n].pose, h) == res.solids[n])
                << "pellet " << n + 1 << " pose does not reproduce its voxels";
        }
    }
}

} // namespace vdbpack::test
