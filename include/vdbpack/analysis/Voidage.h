/// @file analysis/Voidage.h
/// @brief Measuring a packed bed (docs/analysis.md): packing height, axial and radial
/// voidage profiles, bulk voidage, pellet orientation and coordination number.
///
/// Conventions (include/vdbpack/Types.h): lengths in mm, z up, the column axis is
/// x = y = 0 and the inside of the base is at z = 0. Voxel (i, j, k) has its centre at
/// ((i + c.x) h, (j + c.y) h, (k + c.z) h) with c = BedGeometry::centreOffset (0.5 for
/// vdbpack's lattice). Every count is by voxel centre inside the real cylinder: no
/// bounding-box correction. Container walls and tubes are never solid.
///
/// This header is free of OpenVDB: measureSolidGrid() (analysis/GridMeasure.h) measures
/// a grid, io's analyzeBed() (io/Analyze.h) reads one from a .vdb, and analyzeLabels()
/// takes the solid as a plain function so tests can feed synthetic beds.
/// docs/analysis.md describes every figure, the automatic height rule and the outputs.
#pragma once

#include <vdbpack/Types.h>
#include <vdbpack/analysis/AnalysisParams.h>
#include <vdbpack/analysis/Orientation.h>
#include <vdbpack/analysis/Structure.h>
#include <vdbpack/container/Container.h>
#include <vdbpack/PelletRecord.h>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace vdbpack {

/// The column a bed is measured in, and the pellet size lengths are expressed in.
struct BedGeometry {
    double voxelSize = 0;      ///< voxel edge h (mm), > 0
    double innerRadius = 0;    ///< inner radius R of the column (mm), > 0
    double height = 0;         ///< interior height of the column (mm); 0 when unknown
    std::vector<Tube> tubes;   ///< internal tubes (centre and outer diameter, mm)
    double dpv = 0;            ///< volume-equivalent pellet diameter d_pv (mm); 0 when unknown
    double dps = 0;            ///< surface-volume pellet diameter d_ps (mm); 0 when unknown
    /// Voxel (i, j, k) has its centre at ((i + c.x) h, (j + c.y) h, (k + c.z) h), in voxels.
    Vec3d centreOffset = Vec3d::Constant(0.5);
};

/// A solid given voxel by voxel (synthetic beds, other voxel sources).
struct LabelVolume {
    Ijk min;                  ///< inclusive index box that holds every solid voxel
    Ijk max;
    /// @return the pellet id (> 0) of voxel (i, j, k), or 0 for void. Called from
    ///         several threads at once: it must be thread-safe.
    std::function<int32_t(int32_t i, int32_t j, int32_t k)> label;
    bool hasIds = true;       ///< labels are pellet ids (false: any value > 0 is just solid)
};

/// One axial slice: the voxel layers with centres in [z0, z1).
struct AxialSlice {
    double z0 = 0, z1 = 0;    ///< bottom and top (mm)
    double z = 0;             ///< centre (mm)
    double zOverDpv = 0;      ///< centre in pellet diameters d_pv (NaN when d_pv unknown)
    int layers = 0;           ///< voxel layers in the slice (sliceVoxels, fewer at the top)
    long long solid = 0;      ///< pellet voxels in the free cross-section
    long long free = 0;       ///< free voxels (inside R, outside tubes)
    double voidage = 1;       ///< 1 - solid / free
    bool inBulk = false;      ///< counted in the bulk voidage
};

/// One radial ring over the packing height: voxel centres with R - (n+1) w < r <= R - n w.
struct RadialRing {
    double rInner = 0, rOuter = 0;  ///< radii (mm)
    double wallDistance = 0;        ///< distance of the ring's mid radius from the wall (mm)
    double overDpv = 0;             ///< wallDistance / d_pv (NaN when unknown)
    double overDps = 0;             ///< wallDistance / d_ps (NaN when unknown)
    long long solid = 0;            ///< pellet voxels in the ring, 0 <= z < H
    long long voxels = 0;           ///< all voxels of the ring, 0 <= z < H (tube voxels included)
    double voidage = 1;             ///< 1 - solid / voxels (tube voxels count as void)
    double tubeFraction = 0;        ///< fraction of the ring's voxels inside tubes
};

/// A point of the radial profile.
struct ProfilePoint {
    bool found = false;       ///< false when the profile has no such feature
    int ring = -1;            ///< ring index (0 at the wall)
    double wallDistance = 0;  ///< mm
    double overDpv = 0;       ///< in d_pv (NaN when unknown)
    double voidage = 0;
};

/// Contacts between pellets, from face-neighbouring voxels of different pellet ids.
struct ContactStats {
    bool available = false;         ///< false for solids without pellet ids
    long pellets = 0;               ///< pellets in the packing (COM below H)
    long pelletsAbove = 0;          ///< pellets with COM above H (left out of the means)
    long pairs = 0;                 ///< distinct touching pairs (both pellets in the packing)
    double coordination = 0;        ///< mean number of touching neighbours per pellet
    long interiorPellets = 0;       ///< pellets more than 1 d_pv from walls, tubes, base and H
    double coordinationInterior = 0;///< mean over the interior pellets (NaN when none)
    std::vector<long> distribution; ///< distribution[n]: pellets with n neighbours
    /// every touching pair of pellet ids (a < b), the pellets above H included, sorted
    std::vector<std::pair<int32_t, int32_t>> touching;
};

/// How analyzePoses() turned a pose table into a labelled solid.
struct PoseBedStats {
    bool available = false;         ///< false unless the bed came from a pose table
    std::string bedFile;            ///< the bed file that gave the shapes and the container
    long pellets = 0;               ///< rows of the table (pellets voxelised)
    long long claimedVoxels = 0;    ///< voxels claimed by at least one pellet (walls included)
    long long sharedVoxels = 0;     ///< of those, claimed by two or more pellets (counted once as solid)
    long long containerVoxels = 0;  ///< of those, outside the container's free interior: in its walls,
                                    ///< base or tubes or beyond them (not solid; above the rim is free)
};

/// Everything analyzeBed() measures.
struct VoidageResult {
    std::string source;             ///< file analysed ("" for analyzeLabels)
    std::string solidGrid;          ///< which grid is the solid, and the rule
    std::string geometrySource;     ///< where the column geometry came from
    std::string pelletsSource;      ///< pellets.csv used for the orientations ("" none)
    BedGeometry geometry;
    AnalysisParams params;          ///< as used (height as given: <= 0 means auto)
    int orientationBins = 9;

    double packingHeight = 0;       ///< H (mm)
    bool heightAuto = false;        ///< H found automatically
    std::string heightRule;         ///< how H was found, in words

    std::vector<AxialSlice> axial;  ///< from z = 0 up to H
    std::vector<RadialRing> radial; ///< ring 0 at the wall, the last at the axis
    double bulkVoidage = 0;         ///< mean of the slices within [e, H - e], e = endExclusion d_pv
    double bulkStdev = 0;           ///< sample standard deviation of those slices
    int bulkSlices = 0;
    double bulkZ0 = 0, bulkZ1 = 0;  ///< the bulk range [e, H - e] (mm)
    std::string bulkRule;           ///< which slices make the bulk, in words (a bed shorter
                                    ///< than 2 e uses its middle third, and says so)
    double overallVoidage = 0;      ///< 1 - solid / free over the whole 0 <= z < H
    ProfilePoint firstMinimum;      ///< first minimum of the radial profile from the wall
    ProfilePoint firstPeak;         ///< first peak after it
    double columnOverDpv = 0;       ///< D / d_pv (NaN when unknown)
    double dte = 0;                 ///< equivalent tube diameter 4 A / P (mm); 0 without tubes
    double dteOverDpv = 0;          ///< d_te / d_pv (0 without tubes, NaN when d_pv unknown)

    long long solidVoxels = 0;      ///< pellet voxels inside the free region, 0 <= z < H
    OrientationStats orientation;
    ContactStats contacts;
    StructureStats structure;       ///< bands, envelope share, hole occupancy, tilt of the bulk
    PoseBedStats poseBed;           ///< how a pose table was voxelised (analyzePoses only)

    /// PNG images for the report (filled by analyzeBed when AnalyzeOptions::images)
    struct Image {
        std::string name;           ///< file name, e.g. "section-horizontal.png"
        std::string caption;
        std::vector<uint8_t> png;
    };
    std::vector<Image> images;

    /// What the interactive 3-D view of report.html draws (filled with the images): the
    /// pellets at their poses (ids as in the solid) and the shapes of their kinds.
    struct ViewPellets {
        std::vector<PelletRecord> pellets;
        std::vector<PelletKindShape> kinds;
        std::string note;           ///< why the report has no 3-D view ("" when it has one)
    };
    ViewPellets view;

    std::vector<std::string> notes; ///< what was skipped or assumed, in words
    double seconds = 0;             ///< wall time of the measurement
    double imageSeconds = 0;        ///< wall time of the images
};

/// Measure a solid given voxel by voxel (the engine of io's analyzeBed(), without the file).
/// @param poses  pellet poses for the orientation histograms, the tilt histogram and the
///               hole occupancy (null: skipped)
/// @param kinds  the pellet kinds, for the envelope share and the hole occupancy (null:
///               skipped); the solid must be the kinds' shapes voxelised at the poses
///               on the lattice of @a geometry
/// @throws AnalysisError as analyzeBed
VoidageResult analyzeLabels(const LabelVolume& solid, const BedGeometry& geometry,
                            const AnalysisParams& params,
                            const std::vector<PelletRecord>* poses = nullptr,
                            int orientationBins = 9,
                            const std::vector<PelletKindShape>* kinds = nullptr);

/// Parse tubes written "x,y,d;x,y,d;..." (mm): centre and outer diameter of each.
/// "" or "none" gives no tubes.
/// @throws AnalysisError naming the malformed entry
std::vector<Tube> parseTubes(const std::string& text);

/// @return the equivalent tube diameter d_te = 4 A / P (mm) of a column of radius @a R
///         (mm) with @a tubes: A = pi R^2 - sum pi d^2 / 4, P = 2 pi R + sum pi d
double equivalentTubeDiameter(double R, const std::vector<Tube>& tubes);

} // namespace vdbpack
