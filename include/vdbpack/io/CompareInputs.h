/// @file io/CompareInputs.h
/// @brief The inputs of `vdbpack compare`, found and measured the same way: a folder
/// written by `vdbpack pack` (its bed.vdb), the folder of `pack --replicates` (its
/// seed-S/ folders: one bed with its spread), a bed .vdb, or a pose table with a bed file
/// (as `analyze --poses` takes them). Every bed is measured on one lattice with one set of
/// [analysis] parameters and handed to analysis's compareBeds() (docs/analysis.md,
/// *Comparing beds*).
#pragma once

#include <vdbpack/analysis/Compare.h>

#include <string>
#include <utility>
#include <vector>

namespace vdbpack {

/// One input of a comparison.
struct CompareInput {
    std::string path;     ///< a folder, a .vdb or a pose table (.csv)
    std::string bedFile;  ///< for a pose table: its bed file ("" = CompareOptions::bedFile)
};

/// @return the input written as PATH or POSES.csv:BED.toml (the bed file of that table)
CompareInput parseCompareInput(const std::string& text);

/// How compareInputs() measures the beds.
struct CompareOptions {
    /// the lattice of every bed (mm); 0 = the first bed's. A bed on another lattice is
    /// voxelised again from its poses (its pellets.csv with its effective-bed.toml, or a
    /// pose table with its bed file); a .vdb without them is an error.
    double voxelSize = 0;
    std::string bedFile;  ///< the bed file of the pose tables given without one
    /// [analysis] overrides, each (source named in messages, "analysis.key=value"),
    /// applied in order on top of the first bed's [analysis] parameters
    std::vector<std::pair<std::string, std::string>> overrides;
    int orientationBins = 9;           ///< bins of the tilt histograms over 0..90 degrees
    std::vector<std::string> labels;   ///< names of the beds; missing ones are A, B, C, ...
    /// the output folder, checked (and created) once the inputs are found and before they
    /// are measured, so that neither mistake costs a measurement ("" = none)
    std::string outDir;
};

/// Find, measure and compare @a inputs (at least one; the first is the reference).
/// @throws IoError naming the input when it is missing, a folder without a bed, or of an
///         unknown type; AnalysisError or BedFileError naming it when it cannot be measured
///         on the comparison's lattice, or when the beds are not in the same column
Comparison compareInputs(const std::vector<CompareInput>& inputs, const CompareOptions& options);

} // namespace vdbpack
