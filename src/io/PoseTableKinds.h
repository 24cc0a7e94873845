/// @file io/PoseTableKinds.h
/// @brief What a pose table (readPoseTable()) needs of a bed before its pellets are
/// voxelised or packed (private to src/io): each row's pellet kind, and that every pellet
/// can lie in the container. Shared by `analyze --poses` and `pack --from`.
#pragma once

#include <vdbpack/container/Container.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>

#include <string>
#include <vector>

namespace vdbpack::detail {

/// @return the bed's kind of every row: the only kind, or the one the row's kind column names
/// @throws AnalysisError naming the file, line and column when a row's kind is unknown, or the
///         bed has several kinds and the table no kind column
std::vector<const PelletKind*> kindsOfRows(const PoseTable& t, const Bed& bed, const std::string& bedName);

/// @throws AnalysisError naming the file, line and pellet when no part of a pellet can be
///         inside the column @a c
void checkInside(const PoseTable& t, const std::vector<const PelletKind*>& kindOf, const Container& c);

} // namespace vdbpack::detail
