/// @file BedVdbKeys.h
/// @brief The names a bed .vdb uses: its grids and its file and grid metadata keys, the
/// one table that the writer (io/VdbFile, io/PackOutput, grid/GridBuild) and the readers
/// (io/VdbFile, io/AnalyzeVdb, `vdbpack info`) share. docs/vdb-format.md describes what
/// each holds. Plain names, no OpenVDB: low in the tree, so every
/// layer may include it.
#pragma once

namespace vdbpack::vdbkeys {

// Grids.
inline constexpr const char* PELLET_ID = "pellet_id"; ///< int32: the pellet's id (1..N) in its voxels
inline constexpr const char* CONTAINER = "container"; ///< bool: the container's wall, base and tubes
inline constexpr const char* DENSITY = "density";     ///< float: 1 in solid voxels, for renderers

// File metadata.
inline constexpr const char* VOXEL_SIZE = "voxel_size";           ///< double, mm
inline constexpr const char* VERSION = "vdbpack_version";         ///< the writer's version
inline constexpr const char* BED_FILE = "bed_file";               ///< the bed file's text as read
inline constexpr const char* BED_FILE_PATH = "bed_file_path";     ///< where it was read from
inline constexpr const char* EFFECTIVE_BED = "effective_bed";     ///< the bed with overrides, every key explicit (TOML)
inline constexpr const char* PELLET_DIAMETER_DPV_MM = "pellet_diameter_dpv_mm"; ///< largest d_pv, mm
inline constexpr const char* PELLET_DIAMETER_DPS_MM = "pellet_diameter_dps_mm"; ///< d_ps of the kind with the largest d_pv, mm
inline constexpr const char* CONTAINER_KIND = "container_kind";   ///< "column", "box", "mesh"
inline constexpr const char* CONTAINER_TEXT = "container";        ///< one line describing the container
inline constexpr const char* CONTAINER_INNER_RADIUS_MM = "container_inner_radius_mm";
inline constexpr const char* CONTAINER_HEIGHT_MM = "container_height_mm";
inline constexpr const char* CONTAINER_TUBES = "container_tubes"; ///< JSON list of {"x", "y", "diameter"}, mm
inline constexpr const char* SEED = "seed";                       ///< the run's random seed
inline constexpr const char* MODE = "mode";                       ///< the motion model ("cgp", "walk")
inline constexpr const char* PELLET_COUNT = "pellet_count";       ///< pellets in the bed
inline constexpr const char* STOPPED = "stopped";                 ///< why the packing ended (run.json's "stopped")
inline constexpr const char* POSE_TABLE = "pose_table";           ///< a bed voxelised from a pose table: that table

// Grid metadata.
inline constexpr const char* GRID_VOXEL_SIZE_MM = "voxel_size_mm"; ///< double, mm
inline constexpr const char* GRID_VERSION = "vdbpack_version";

} // namespace vdbpack::vdbkeys
