/// @file io/Analyze.h
/// @brief Measuring beds from files: a bed .vdb (ours or another tool's), or a pose table
/// (a bed from DEM, Blender or vdbpack itself) voxelised with a bed file's shapes. These
/// read the files (the .vdb through io/VdbFile.h, pose tables through io/PelletsCsv.h,
/// bed files through io/BedFile.h) and hand grids to analysis's measureSolidGrid().
///
/// A pose table is measured the way a packed bed is: every pellet is voxelised at its
/// pose with the library's voxeliser, the labelled solid and the container grid are built
/// as a packed bed has them, and the same engine measures them (docs/analysis.md, *Pose
/// tables*).
///
/// Rigid-body beds overlap slightly: a voxel claimed by two pellets is solid once (it
/// keeps the lower id), pellet voxels in the container's walls, base or tubes (or beyond
/// them) are left out of the solid; both are counted (VoidageResult::poseBed) and are
/// never an error.
#pragma once

#include <vdbpack/analysis/Voidage.h>

#include <optional>
#include <string>
#include <vector>

namespace vdbpack {

struct Bed;

/// Geometry given on the command line; set fields replace the file's metadata.
struct GeometryOptions {
    double columnDiameter = 0;             ///< inner diameter D (mm); 0 = from the file
    double columnHeight = 0;               ///< interior height (mm); 0 = from the file
    std::optional<std::vector<Tube>> tubes;///< internal tubes; unset = from the file
    double voxelSize = 0;                  ///< h (mm), only for files without voxel_size
    double dpv = 0;                        ///< d_pv (mm); 0 = from the file
    double dps = 0;                        ///< d_ps (mm); 0 = from the file
};

/// How analyzeBed() reads its input.
struct AnalyzeOptions {
    GeometryOptions geometry;
    std::string gridName;      ///< solid grid to use; "" picks pellet_id, then density, then the only grid
    std::string pelletsCsv;    ///< pose table; "" uses pellets.csv next to the .vdb when present
    std::string bedFile;       ///< bed file giving the pellet shapes; "" uses the one in the metadata
    const Bed* bed = nullptr;  ///< the bed itself, when the caller has it (pack): its shapes, before bedFile
    int orientationBins = 9;   ///< bins of the orientation histograms over 0..90 degrees
    bool images = true;        ///< render the cross-sections and the 3-D picture
};

/// Measure a bed .vdb written by `vdbpack pack`, or any .vdb that follows the
/// conventions of docs/analysis.md.
/// The solid is the Int32 grid `pellet_id` (active voxels > 0, pellet ids), else a float
/// or double grid (active voxels > 0.5, e.g. `density` or a CT scan), else a bool or
/// mask grid (active voxels that are on). The column comes from the file metadata
/// (container_inner_radius_mm, container_height_mm, container_tubes) unless
/// @a options give it.
/// @param params   rings, slice thickness (voxels), packing height (mm, <= 0 automatic),
///                 end exclusion (d_pv)
/// @throws IoError when the file cannot be read; AnalysisError when it holds no usable
///         grid, lacks geometry, has non-uniform voxels, or the parameters do not fit
///         (rings narrower than a voxel, H above the column, ...). Messages name the
///         file and what is missing.
VoidageResult analyzeBed(const std::string& vdbPath, const AnalysisParams& params,
                         const AnalyzeOptions& options = {});

/// @return the [analysis] parameters stored in a bed .vdb (its effective_bed), or
///         nothing when the file has none
/// @throws IoError when the file cannot be read
std::optional<AnalysisParams> storedAnalysisParams(const std::string& vdbPath);

/// How analyzePoses() measures a pose table.
struct PoseAnalyzeOptions {
    double dpv = 0;            ///< d_pv (mm); 0 = the largest of the bed's kinds
    double dps = 0;            ///< d_ps (mm); 0 = that of the kind with the largest d_pv
    int orientationBins = 9;   ///< bins of the orientation histograms over 0..90 degrees
    bool images = true;        ///< render the cross-sections and the 3-D picture
    /// write bed.vdb and pellets.csv of the voxelised bed into this folder ("" = none);
    /// pellets are numbered 1..N in table order there, as in the pellet_id grid
    std::string bedOutDir;
};

/// Measure the pose table @a posesPath (readPoseTable(): id, x_mm, y_mm, z_mm, qw, qx,
/// qy, qz, optionally kind) with the pellet shapes, the container and the voxel size of
/// @a bed. With one pellet kind the rows need no kind; with several each row must name
/// one. Pellets get the ids 1..N in table order (messages name the table's own ids).
/// @param params  rings, slice thickness (voxels), packing height (mm, <= 0 automatic),
///                end exclusion (d_pv)
/// @throws IoError for an unreadable or malformed table; AnalysisError naming the file,
///         line and column for an unknown kind, a missing kind column, a pellet far
///         outside the container, a container that is not a column, or when
///         options.bedOutDir would overwrite the table
VoidageResult analyzePoses(const std::string& posesPath, const Bed& bed, const AnalysisParams& params,
                           const PoseAnalyzeOptions& options = {});

} // namespace vdbpack
