/// @file io/StartPoses.h
/// @brief `pack --from POSES.csv`: a bed that another tool (or another run) made, as the
/// start of a run that settles it.
#pragma once

#include <vdbpack/io/BedFile.h>
#include <vdbpack/packing/Packer.h>

#include <string>
#include <vector>

namespace vdbpack {

/// The pellets of the pose table @a path (readPoseTable(): pellets.csv, or a table of
/// another tool) as the start pellets of a run of @a bed: each row's kind as `analyze
/// --poses` reads it (the only kind, or the one its kind column names), each pellet
/// checked to lie in the container. The bed's population becomes exactly those pellets
/// (each kind's count is its number of rows, no fill height), so the run feeds nothing
/// more: it settles the given bed.
/// @throws IoError or AnalysisError naming the file, the line and the column of a bad row
std::vector<StartPellet> startFromPoses(const std::string& path, Bed& bed);

} // namespace vdbpack
