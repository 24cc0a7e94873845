/// @file PelletRecord.h
/// @brief One pellet of a bed: id, kind, shape and pose; a row of pellets.csv
/// (io/PelletsCsv.h). Low in the tree, shared by the engine, the analysis and io.
#pragma once

#include <vdbpack/Types.h>

#include <string>

namespace vdbpack {

struct PelletRecord {
    int id = 0;            ///< 1..N, the value of the pellet in the pellet_id grid
    std::string kind;      ///< name of the pellet kind in the bed file
    std::string shape;     ///< shape kind ("ring", "mesh", ...)
    Pose pose;             ///< COM (mm) and body-to-world rotation
};

} // namespace vdbpack
