/// @file io/PelletsCsv.h
/// @brief The pose table pellets.csv: one row per pellet,
/// `id,kind,shape,x_mm,y_mm,z_mm,qw,qx,qy,qz` (COM in mm, quaternion body to world, w first).
/// Text fields holding a comma or a double quote are quoted as in RFC 4180.
#pragma once

#include <vdbpack/PelletRecord.h>
#include <vdbpack/Types.h>

#include <string>
#include <vector>

namespace vdbpack {


/// Write the table atomically (temporary file, then rename). Numbers are written with
/// enough digits (%.17g) to round-trip exactly.
/// @throws IoError naming the file
void writePelletsCsv(const std::string& path, const std::vector<PelletRecord>& pellets);

/// @throws IoError naming the file and line of a malformed row
std::vector<PelletRecord> readPelletsCsv(const std::string& path);

/// A pose table from vdbpack or another tool (DEM, Blender), read by readPoseTable().
struct PoseTable {
    std::string path;                  ///< the file read
    std::vector<std::string> columns;  ///< the header's column names, in file order
    bool hasKind = false;              ///< the table has a `kind` column
    std::vector<PelletRecord> pellets; ///< in table order; id as given (any integer, unique);
                                       ///< kind and shape "" without those columns;
                                       ///< rotation normalised to a unit quaternion
    std::vector<size_t> lines;         ///< the line of each row in the file (1 = the header)
};

/// Read a pose table whose header names its columns: id, x_mm, y_mm, z_mm, qw, qx, qy,
/// qz are required (the centre of mass in mm and the quaternion body to world, w first),
/// kind and shape are optional, and other columns are ignored; pellets.csv is one. Ids
/// may start at 0 (any integer, each once).
/// @throws IoError naming the file, the line and the column of the first problem: a
///         missing column, a row with another number of fields, a value that is not a
///         (finite) number, a repeated id, a quaternion of zero length, no rows at all
PoseTable readPoseTable(const std::string& path);

} // namespace vdbpack
