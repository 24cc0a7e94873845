/// @file analysis/Orientation.h
/// @brief Histograms of the angle between each pellet's axis and the column axis.
///
/// The pellet axis is body z rotated to world by the pose's quaternion (the axis of
/// cylinders, rings and extrudates). The angle is folded into [0, 90] degrees, since
/// an axis has no sign: 0 is a pellet standing upright, 90 one lying flat.
#pragma once

#include <vdbpack/PelletRecord.h>

#include <string>
#include <vector>

namespace vdbpack {

/// One histogram over [0, 90] degrees in equal bins.
struct AngleHistogram {
    std::vector<double> edgesDeg;        ///< bins + 1 bin edges (degrees)
    std::vector<long> counts;            ///< pellets per bin
    long total = 0;                      ///< pellets counted
    double meanDeg = 0;                  ///< mean angle (degrees; NaN when empty)
};

struct OrientationStats {
    bool available = false;              ///< false when no poses were given
    AngleHistogram all;                  ///< every pellet with its COM in 0 <= z < H
    AngleHistogram wall;                 ///< those with the COM within wallLayer of the wall
    double wallLayer = 0;                ///< width of the wall layer (mm): 1 d_pv
    /// Fraction of randomly oriented axes expected in each bin: cos(a0) - cos(a1).
    std::vector<double> randomFraction;
};

/// @return the angle (degrees, 0..90) between the axis of a pellet at @a pose and z
double axisTiltDegrees(const Pose& pose);

/// Histograms of the pellets of @a poses whose COM lies inside the column (r < R) and in
/// 0 <= z < @a height; the wall layer holds those with R - r <= @a wallLayer.
/// @param bins        number of equal bins over 0..90 degrees, >= 1
/// @param R           column inner radius (mm)
/// @param height      packing height H (mm)
/// @param wallLayer   width of the wall layer (mm); <= 0 leaves the wall histogram empty
OrientationStats orientationHistograms(const std::vector<PelletRecord>& poses, int bins, double R,
                                       double height, double wallLayer);

/// @return the histogram of the tilts of the pellets of @a poses whose COM lies inside
///         the column (r < R) with z0 <= z <= z1 (the bulk pellets of the structure figures)
/// @param bins  equal bins over 0..90 degrees, >= 1
/// @param R     column inner radius (mm)
/// @param z0    bottom of the height range (mm)
/// @param z1    top of the height range (mm)
AngleHistogram tiltHistogram(const std::vector<PelletRecord>& poses, int bins, double R, double z0, double z1);

/// @return the share of the same pellets whose tilt lies in [a0, a1) degrees (NaN when
///         there are none)
/// @param a0, a1  the tilt range (degrees)
double tiltShare(const std::vector<PelletRecord>& poses, double R, double z0, double z1, double a0, double a1);

} // namespace vdbpack
