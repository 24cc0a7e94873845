/// @file io/VdbFile.h
/// @brief OpenVDB grids of a bed and the .vdb file that holds them.
///
/// This header includes OpenVDB: include it only from .cpp files that need grids.
///
/// A bed .vdb holds
/// - `pellet_id`: Int32 grid, background 0, value 1..N inside pellet N (active voxels);
/// - `container`: Bool grid of obstacle voxels (walls, base, tubes);
/// - `density`: float fog volume, 1 inside pellets (Blender renders fog grids by this name);
/// and file metadata (see docs/vdb-format.md): `vdbpack_version`, `voxel_size` (mm),
/// `bed_file` (the bed file text), `seed`, and the container geometry.
/// Every grid uses latticeTransform(h): voxel (i, j, k) has its centre at
/// ((i + 0.5) h, (j + 0.5) h, (k + 0.5) h) mm.
#pragma once

#include <vdbpack/grid/Grids.h>

#include <openvdb/openvdb.h>

#include <map>
#include <string>
#include <vector>

namespace vdbpack {

/// The grids and metadata of one bed file.
struct BedVdb {
    double voxelSize = 0;                        ///< mm
    openvdb::Int32Grid::Ptr pelletId;            ///< may be null when reading foreign files
    openvdb::BoolGrid::Ptr container;            ///< may be null
    openvdb::FloatGrid::Ptr density;             ///< may be null
    std::map<std::string, std::string> metadata; ///< file metadata as text (numbers formatted %.17g)
};

/// Write the bed atomically (temporary file, then rename). Writes the three grids that
/// are set, under their canonical names (the caller's grids are not modified), each
/// with grid metadata voxel_size_mm and vdbpack_version; and the file metadata: every
/// entry of bed.metadata as a string, then voxel_size (double) and vdbpack_version,
/// which are always written by the writer (map entries of those names are ignored).
/// @throws IoError naming the file
void writeBedVdb(const std::string& path, const BedVdb& bed);

/// What a .vdb holds, read without the grids' trees: the file metadata, and each grid's
/// name, value type, transform and grid metadata.
struct VdbHeader {
    openvdb::MetaMap::Ptr metadata;              ///< file metadata (never null)
    std::vector<openvdb::GridBase::Ptr> grids;   ///< the grids without their trees, in file order

    /// @return the grid named @a name, or null
    const openvdb::GridBase* grid(const std::string& name) const;
};

/// Relative tolerance of every voxel-size comparison of a read (between grids, axes and
/// metadata): float transforms written by other tools round at about 1e-7.
constexpr double VOXEL_SIZE_TOLERANCE = 1e-6;

/// @return @a meta as text: strings as they are, doubles and floats as %.17g, booleans
///         true/false, anything else as OpenVDB prints it
std::string metadataText(const openvdb::Metadata& meta);

/// Read the header of the .vdb @a path (the one place a .vdb file is opened for reading).
/// @throws IoError naming the file when it is missing, a folder, unreadable or not an
///         OpenVDB file
VdbHeader readVdbHeader(const std::string& path);

/// Read grid @a name of @a path with its tree (each call opens the file itself, so grids
/// can be read in parallel).
/// @throws IoError naming the file as readVdbHeader()
openvdb::GridBase::Ptr readVdbGrid(const std::string& path, const std::string& name);

/// Read a bed written by writeBedVdb (or any .vdb with grids of those names). The file
/// metadata voxel_size goes to voxelSize (from the grids when absent); every other file
/// metadata item goes to metadata as text (vdbpack_version included).
/// @throws IoError naming the file when it cannot be read, holds none of the grids, a
///         grid has the wrong value type, or the grids' voxel sizes are not uniform and
///         equal (to each other and to the voxel_size metadata)
BedVdb readBedVdb(const std::string& path);

} // namespace vdbpack
