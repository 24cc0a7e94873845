/// @file tests/grid/GridTestUtil.h
/// @brief Voxel sets of known shape (boxes, balls, a hollow tube) and a grid comparison,
/// shared by the grid and .vdb tests.
#pragma once

#include <vdbpack/grid/VoxelSet.h>

#include <openvdb/openvdb.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace vdbpack::test {

/// Box [i0, i0+ni) x [j0, j0+nj) x [k0, k0+nk) of voxels.
inline VoxelSet makeBox(int32_t i0, int32_t j0, int32_t k0, int32_t ni, int32_t nj, int32_t nk)
{
    VoxelSet s;
    s.reset(i0, j0, ni, nj);
    const Span run{k0, k0 + nk - 1};
    for (int32_t n = 0; n < ni * nj; ++n) s.addColumn(&run, &run + 1);
    s.finish();
    return s;
}

/// Voxels within @a r (index units) of voxel (ci, cj, ck).
inline VoxelSet makeBall(int32_t ci, int32_t cj, int32_t ck, int32_t r)
{
    VoxelSet s;
    s.reset(ci - r, cj - r, 2 * r + 1, 2 * r + 1);
    for (int32_t i = ci - r; i <= ci + r; ++i) {
        for (int32_t j = cj - r; j <= cj + r; ++j) {
            const int32_t d2 = (i - ci) * (i - ci) + (j - cj) * (j - cj);
            if (d2 > r * r) {
                s.addColumn(nullptr, nullptr);
                continue;
            }
            const int32_t half = int32_t(std::floor(std::sqrt(double(r * r - d2))));
            const Span run{ck - half, ck + half};
            s.addColumn(&run, &run + 1);
        }
    }
    s.finish();
    return s;
}

/// A tube along z with a floor and a gap: two runs in the wall columns, one in the
/// floor-only columns, nothing inside; long runs cross several leaves and z < 0.
inline VoxelSet makeHollow(int32_t i0, int32_t j0)
{
    VoxelSet s;
    s.reset(i0, j0, 7, 6);
    for (int32_t a = 0; a < 7; ++a) {
        for (int32_t b = 0; b < 6; ++b) {
            const bool wall = a == 0 || a == 6 || b == 0 || b == 5;
            const Span wallRuns[2] = {{-21, 3}, {6, 30}};
            const Span floorRun{-21, -19};
            if (wall) s.addColumn(wallRuns, wallRuns + 2);
            else if (a == 3 && b == 2) s.addColumn(nullptr, nullptr);
            else s.addColumn(&floorRun, &floorRun + 1);
        }
    }
    s.finish();
    return s;
}

/// Expect equal trees (topology and every active value), names and transforms.
template <typename GridT>
void expectSameGrid(const GridT& a, const GridT& b)
{
    EXPECT_EQ(a.getName(), b.getName());
    EXPECT_EQ(a.activeVoxelCount(), b.activeVoxelCount());
    EXPECT_TRUE(a.tree().hasSameTopology(b.tree()));
    EXPECT_EQ(a.background(), b.background());
    EXPECT_EQ(a.transform(), b.transform());
    EXPECT_EQ(a.getGridClass(), b.getGridClass());
    auto acc = b.getConstAccessor();
    size_t mismatches = 0;
    for (auto it = a.cbeginValueOn(); it; ++it) {
        if (!it.isVoxelValue()) {
            // Tiles: compare their value at the tile origin.
            if (acc.getValue(it.getCoord()) != *it || !acc.isValueOn(it.getCoord())) ++mismatches;
            continue;
        }
        if (acc.getValue(it.getCoord()) != *it || !acc.isValueOn(it.getCoord())) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0u);
}

} // namespace vdbpack::test
