/// @file analysis/AnalysisParams.h
/// @brief Parameters of bed measurement (docs/analysis.md).
#pragma once

namespace vdbpack {

struct AnalysisParams {
    int rings = 50;             ///< number of equal-width radial rings from the wall to the axis
    int sliceVoxels = 5;        ///< thickness of an axial slice, in voxels
    double height = 0;          ///< packing height H (mm); <= 0 finds it automatically
    double endExclusion = 1.0;  ///< end effects cut at base and top, in pellet diameters d_pv
};

} // namespace vdbpack
