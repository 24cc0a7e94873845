/// @file grid/Grids.h
/// @brief The OpenVDB grids of a bed, built from the lattice's voxel sets and the
/// container (src/grid/GridBuild.cpp); io/VdbFile.h writes and reads them.
///
/// This header includes OpenVDB: include it only from .cpp files that need grids.
/// Every grid uses latticeTransform(h): voxel (i, j, k) has its centre at
/// ((i + 0.5) h, (j + 0.5) h, (k + 0.5) h) mm.
#pragma once

#include <vdbpack/container/Container.h>
#include <vdbpack/grid/VoxelSet.h>

#include <openvdb/openvdb.h>

#include <vector>

namespace vdbpack {

/// Initialise OpenVDB once (thread-safe, cheap to call again).
void initOpenVdb();

/// @return the transform of every vdbpack grid for voxel edge @a h (mm)
openvdb::math::Transform::Ptr latticeTransform(double h);

/// Build the pellet_id grid: voxels of solids[n] get value n + 1 (null or empty entries
/// keep their id and add nothing). Uses TBB over pellets; the result does not depend on
/// the thread count.
/// @param h  voxel edge (mm), > 0
/// @throws Error when two solids share a voxel (the message names both ids, the first
///         such pair in id order)
openvdb::Int32Grid::Ptr buildPelletIdGrid(const std::vector<const VoxelSet*>& solids, double h);

/// Build the obstacle grid of a container (named "container"), sampling every column of
/// its bounds with Container::obstacleRuns at the voxel centres. Uses TBB over slabs of
/// columns, so obstacleRuns must be safe to call from several threads (it is const).
/// Fully covered 8^3 blocks are stored as active tiles.
/// @param h  voxel edge (mm), > 0
openvdb::BoolGrid::Ptr buildObstacleGrid(const Container& container, double h);

/// Build the `density` fog volume: 1.0 wherever @a pelletId is active.
openvdb::FloatGrid::Ptr buildDensityGrid(const openvdb::Int32Grid& pelletId);

} // namespace vdbpack
