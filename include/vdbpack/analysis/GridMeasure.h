/// @file analysis/GridMeasure.h
/// @brief Measure an OpenVDB solid grid: the engine, the structure figures and the
/// pictures of the report. io's analyzeBed() (a .vdb file) and analyzePoses() (a pose
/// table voxelised in memory) read their inputs and call it.
///
/// This header includes OpenVDB: include it only from .cpp files that need grids.
#pragma once

#include <vdbpack/analysis/Voidage.h>

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

namespace vdbpack {

/// What the measurement of a grid needs besides the grid.
struct GridMeasureInput {
    std::string what;                                      ///< names the input in error messages
    BedGeometry geometry;
    AnalysisParams params;
    const std::vector<PelletRecord>* poses = nullptr;      ///< null: no orientation, tilt, hole fill
    const std::vector<PelletKindShape>* kinds = nullptr;   ///< null: no envelope share, hole fill
    int orientationBins = 9;
    bool images = true;                                    ///< render the pictures
    openvdb::BoolGrid::ConstPtr container;                 ///< the container grid for the pictures (may be null)
};

/// Measure @a grid of value type @a valueType ("int32": pellet ids > 0; "float",
/// "double": solid > 0.5; "bool", "mask": solid where on; active voxels and tiles only).
/// @throws AnalysisError prefixed with in.what
VoidageResult measureSolidGrid(const openvdb::GridBase::Ptr& grid, const std::string& valueType, const GridMeasureInput& in);

} // namespace vdbpack
